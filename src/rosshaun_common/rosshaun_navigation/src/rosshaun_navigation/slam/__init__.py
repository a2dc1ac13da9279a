"""RBPF grid SLAM (gmapping's algorithm) with no ROS dependency; the slam_gmapping node wraps it."""
from .params import ParamError, SlamParams
from .rbpf import GridSlam, SlamStats, effective_sample_size, low_variance_resample, normalized_weights
from .tilemap import TileMap

__all__ = ["GridSlam", "ParamError", "SlamParams", "SlamStats", "TileMap", "effective_sample_size",
           "low_variance_resample", "normalized_weights"]
