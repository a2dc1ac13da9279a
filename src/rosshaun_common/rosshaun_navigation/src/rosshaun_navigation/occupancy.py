"""Occupancy grids and the map_server map format (YAML + image), with no ROS dependency.

One grid type serves the simulator's true raster, SLAM, map_server / map_saver, amcl, the
costmaps and the mow planner. Cell values follow nav_msgs/OccupancyGrid: -1 unknown, 0 free ..
100 occupied. ``data[row, col]``: row 0 is the cell row at the origin's y (the image's bottom),
col 0 the column at the origin's x, as in OccupancyGrid's row-major data.

The YAML format is map_server's (http://wiki.ros.org/map_server): ``image``, ``resolution``,
``origin`` [x, y, yaw], ``negate``, ``occupied_thresh``, ``free_thresh`` and ``mode``
(trinary, scale or raw)::

    >>> grid = OccupancyMap.empty(width=40, height=20, resolution=0.05, origin=(-1.0, -0.5, 0.0))
    >>> grid.world_to_cell(0.0, 0.0)
    (20, 10)
"""
import math
import os
import tempfile
from dataclasses import dataclass, field

import numpy as np
import yaml

UNKNOWN = -1
FREE = 0
OCCUPIED = 100
MODES = ("trinary", "scale", "raw")


class MapError(ValueError):
    """A map file is missing or malformed; the message names the file and the field."""


@dataclass
class OccupancyMap:
    """A 2D occupancy grid: ``data`` int8 (height x width), ``resolution`` m/cell, ``origin``
    (x, y, yaw) of cell (0, 0)'s outer corner in ``frame_id``."""

    data: np.ndarray
    resolution: float
    origin: tuple = (0.0, 0.0, 0.0)
    frame_id: str = "map"
    extras: dict = field(default_factory=dict)

    def __post_init__(self):
        self.data = np.asarray(self.data, dtype=np.int8)
        if self.data.ndim != 2:
            raise ValueError(f"occupancy data must be 2-D, got shape {self.data.shape}")
        if not self.resolution > 0:
            raise ValueError(f"resolution must be > 0, got {self.resolution}")
        self.origin = tuple(float(v) for v in self.origin)

    @classmethod
    def empty(cls, width, height, resolution, origin=(0.0, 0.0, 0.0), value=UNKNOWN, frame_id="map"):
        return cls(np.full((height, width), value, dtype=np.int8), resolution, origin, frame_id)

    @property
    def width(self) -> int:
        return self.data.shape[1]

    @property
    def height(self) -> int:
        return self.data.shape[0]

    def _to_map_frame(self, x, y):
        """World (frame_id) coordinates into the grid's unrotated frame."""
        ox, oy, yaw = self.origin
        dx, dy = np.asarray(x, dtype=float) - ox, np.asarray(y, dtype=float) - oy
        if yaw == 0.0:
            return dx, dy
        c, s = math.cos(yaw), math.sin(yaw)
        return c * dx + s * dy, -s * dx + c * dy

    def world_to_cell(self, x, y):
        """(col, row) of the cell containing world point(s) (x, y); may lie outside the grid."""
        mx, my = self._to_map_frame(x, y)
        col = np.floor(mx / self.resolution).astype(int)
        row = np.floor(my / self.resolution).astype(int)
        if col.ndim == 0:
            return int(col), int(row)
        return col, row

    def cell_to_world(self, col, row):
        """World coordinates of the centre(s) of cell(s) (col, row)."""
        ox, oy, yaw = self.origin
        mx = (np.asarray(col, dtype=float) + 0.5) * self.resolution
        my = (np.asarray(row, dtype=float) + 0.5) * self.resolution
        c, s = math.cos(yaw), math.sin(yaw)
        x, y = ox + c * mx - s * my, oy + s * mx + c * my
        if np.ndim(x) == 0:
            return float(x), float(y)
        return x, y

    def in_bounds(self, col, row):
        col, row = np.asarray(col), np.asarray(row)
        return (col >= 0) & (col < self.width) & (row >= 0) & (row < self.height)

    def occupied(self, threshold=65):
        """Boolean mask of cells with occupancy >= threshold (unknown is not occupied)."""
        return self.data >= threshold

    def free(self, threshold=25):
        """Boolean mask of known cells with occupancy <= threshold."""
        return (self.data >= 0) & (self.data <= threshold)

    def copy(self):
        return OccupancyMap(self.data.copy(), self.resolution, self.origin, self.frame_id, dict(self.extras))


# --- map_server YAML + image ------------------------------------------------------------------

def _require(meta, key, path):
    if key not in meta:
        raise MapError(f"{path}: missing field '{key}'")
    return meta[key]


def _read_image(path):
    from PIL import Image  # python3-pil; imported here so the grid type needs no imaging library

    try:
        with Image.open(path) as img:
            img.load()
            has_alpha = img.mode in ("LA", "RGBA") or (img.mode == "P" and "transparency" in img.info)
            rgba = np.asarray(img.convert("RGBA"), dtype=np.float64)
            grey = np.asarray(img.convert("L"), dtype=np.int64) if img.mode in ("L", "P", "1", "LA") else None
    except FileNotFoundError as e:
        raise MapError(f"{path}: map image not found") from e
    except OSError as e:
        raise MapError(f"{path}: cannot read map image: {e}") from e
    return rgba, grey, has_alpha


def load_map(yaml_path, frame_id="map") -> OccupancyMap:
    """Load a map_server map (YAML + image) as map_server does."""
    try:
        with open(yaml_path) as f:
            meta = yaml.safe_load(f)
    except FileNotFoundError as e:
        raise MapError(f"{yaml_path}: map file not found") from e
    except yaml.YAMLError as e:
        raise MapError(f"{yaml_path}: not valid YAML: {e}") from e
    if not isinstance(meta, dict):
        raise MapError(f"{yaml_path}: expected a mapping of map fields")
    image = _require(meta, "image", yaml_path)
    try:
        resolution = float(_require(meta, "resolution", yaml_path))
        origin = [float(v) for v in _require(meta, "origin", yaml_path)]
        negate = int(meta.get("negate", 0))
        occupied_thresh = float(meta.get("occupied_thresh", 0.65))
        free_thresh = float(meta.get("free_thresh", 0.196))
    except (TypeError, ValueError) as e:
        raise MapError(f"{yaml_path}: bad value in resolution, origin, negate or thresholds: {e}") from e
    if resolution <= 0:
        raise MapError(f"{yaml_path}: field 'resolution' must be > 0")
    if len(origin) != 3:
        raise MapError(f"{yaml_path}: field 'origin' must be [x, y, yaw]")
    if negate not in (0, 1):
        raise MapError(f"{yaml_path}: field 'negate' must be 0 or 1")
    if not 0.0 <= free_thresh < occupied_thresh <= 1.0:
        raise MapError(f"{yaml_path}: need 0 <= free_thresh < occupied_thresh <= 1")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise MapError(f"{yaml_path}: field 'mode' must be one of {', '.join(MODES)}, got {mode!r}")
    image_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
    rgba, grey, has_alpha = _read_image(image_path)

    if mode == "raw":
        values = grey if grey is not None else rgba[..., :3].mean(axis=2).astype(np.int64)
        data = np.where(values > 100, UNKNOWN, values)
    else:
        # map_server averages the colour channels, then maps brightness to occupancy probability.
        mean = rgba[..., :3].mean(axis=2)
        occ = mean / 255.0 if negate else (255.0 - mean) / 255.0
        data = np.full(occ.shape, UNKNOWN, dtype=np.int64)
        data[occ > occupied_thresh] = OCCUPIED
        data[occ < free_thresh] = FREE
        if mode == "scale":
            between = (occ >= free_thresh) & (occ <= occupied_thresh)
            data[between] = np.rint(99.0 * (occ[between] - free_thresh) / (occupied_thresh - free_thresh))
            if has_alpha:
                data[rgba[..., 3] < 255] = UNKNOWN
    grid = OccupancyMap(np.flipud(data).astype(np.int8), resolution, tuple(origin), frame_id)
    grid.extras = {"negate": negate, "occupied_thresh": occupied_thresh, "free_thresh": free_thresh, "mode": mode}
    return grid


def _atomic_write(path, data: bytes):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def encode_pixels(grid: OccupancyMap, mode="trinary", occupied_thresh=65, free_thresh=25):
    """Image pixels (top row first) for ``grid`` as map_saver writes them."""
    data = np.flipud(grid.data).astype(np.int64)
    if mode == "trinary":
        pixels = np.full(data.shape, 205, dtype=np.uint8)
        pixels[(data >= 0) & (data <= free_thresh)] = 254
        pixels[data >= occupied_thresh] = 0
    elif mode == "scale":
        pixels = np.full(data.shape, 205, dtype=np.uint8)
        known = data >= 0
        pixels[known] = np.rint(255.0 - 2.55 * data[known]).astype(np.uint8)
    elif mode == "raw":
        pixels = np.where(data < 0, 255, data).astype(np.uint8)
    else:
        raise MapError(f"unknown map mode {mode!r}; expected one of {', '.join(MODES)}")
    return pixels


def save_map(basename, grid: OccupancyMap, mode="trinary", occupied_thresh=0.65, free_thresh=0.196,
             threshold_occupied=None, threshold_free=None):
    """Write ``basename``.pgm and ``basename``.yaml as map_saver does, each atomically (the image
    first, so a YAML never points at a missing or half-written image). Returns the YAML path.

    ``threshold_occupied`` / ``threshold_free`` (0..100, map_saver's --occ / --free, default the
    YAML thresholds x 100) decide which cell values become occupied / free pixels in trinary mode;
    the YAML always carries ``occupied_thresh`` / ``free_thresh`` for reading the image back."""
    if mode not in MODES:
        raise MapError(f"unknown map mode {mode!r}; expected one of {', '.join(MODES)}")
    occ = int(round(occupied_thresh * 100)) if threshold_occupied is None else int(threshold_occupied)
    free = int(round(free_thresh * 100)) if threshold_free is None else int(threshold_free)
    pixels = encode_pixels(grid, mode, occ, free)
    header = f"P5\n# CREATOR: rosshaun map_saver {grid.resolution:.3f} m/pix\n{grid.width} {grid.height}\n255\n"
    image_path = basename + ".pgm"
    _atomic_write(image_path, header.encode("ascii") + pixels.tobytes())
    meta = {
        "image": os.path.basename(image_path),
        "resolution": float(grid.resolution),
        "origin": [float(v) for v in grid.origin],
        "negate": 0,
        "occupied_thresh": float(occupied_thresh),
        "free_thresh": float(free_thresh),
    }
    if mode != "trinary":
        meta["mode"] = mode
    yaml_path = basename + ".yaml"
    _atomic_write(yaml_path, yaml.safe_dump(meta, default_flow_style=None, sort_keys=False).encode())
    return yaml_path
