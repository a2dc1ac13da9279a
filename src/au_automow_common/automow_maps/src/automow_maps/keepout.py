"""The keepout mask move_base's global costmap closes to the robot's centre (no ROS).

The zones keep the plan's base_link poses in the safety zone; the keepout mask closes everything
farther than ``margin`` outside it: beyond the recorded boundary and round each no-go island.
Without it move_base's own global planner routes a transit round a tree straight across a
flower bed, whose border stones are below the scanner's plane and not in the SLAM map (session
8: the demo's robot wedged its corner on them, odometry ran on, amcl lost it). With the default
margin (the safety offset) the outer edge of the mask is the recorded boundary itself, where the
operator drove the robot's centre, and a no-go island's closed area reaches ``no_go_margin``
outside the loop driven round it.

The mask is a nav_msgs/OccupancyGrid as Nav2's keepout filter reads one: 100 kept out, 0 open,
covering the boundary and ``border`` metres round it (off the mask nothing is kept out).
"""
import math
from dataclasses import dataclass

import numpy as np
from rosshaun_navigation.occupancy import OccupancyMap

from .geometry import ZoneError, contains_points, grow

KEPT_OUT = 100
OPEN = 0


@dataclass(frozen=True)
class KeepoutParams:
    """field_publisher's ``~keepout_*`` parameters; ``from_params(get)`` validates them."""

    margin: float = 0.30      # ~keepout_margin [m]: safety zone -> edge of the kept-out area
    resolution: float = 0.05  # ~keepout_resolution [m/cell]
    border: float = 2.0       # ~keepout_border [m]: the mask reaches this far beyond the boundary

    @classmethod
    def from_params(cls, get, prefix="~keepout_"):
        checks = {"margin": (lambda v: 0.0 <= v < 50.0, "must be in [0, 50) m"),
                  "resolution": (lambda v: 0.005 <= v <= 1.0, "must be in [0.005, 1] m"),
                  "border": (lambda v: 0.0 <= v < 100.0, "must be in [0, 100) m")}
        values = {}
        for name, (ok, why) in checks.items():
            raw = get(prefix + name, getattr(cls, name))
            try:
                value = float(raw)
            except (TypeError, ValueError) as e:
                raise ValueError(f"{prefix}{name}: expected a number, got {raw!r}") from e
            if not ok(value):
                raise ValueError(f"{prefix}{name}: {why}, got {value}")
            values[name] = value
        return cls(**values)


def keepout_mask(safety, boundary, params: KeepoutParams = KeepoutParams(), frame_id="map") -> OccupancyMap:
    """The mask: KEPT_OUT outside ``safety`` grown by ``params.margin``, OPEN inside; covering
    ``boundary``'s bounds plus ``params.border``."""
    if safety.is_empty or boundary.is_empty:
        raise ZoneError("keepout: the safety zone or the boundary is empty")
    res = params.resolution
    x0, y0, x1, y1 = boundary.bounds
    x0 = math.floor((x0 - params.border) / res) * res
    y0 = math.floor((y0 - params.border) / res) * res
    width = int(math.ceil((x1 + params.border - x0) / res))
    height = int(math.ceil((y1 + params.border - y0) / res))
    xs = x0 + (np.arange(width) + 0.5) * res
    ys = y0 + (np.arange(height) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    allowed = grow(safety, params.margin) if params.margin > 0 else safety
    data = np.where(contains_points(allowed, gx, gy), OPEN, KEPT_OUT).astype(np.int8)
    return OccupancyMap(data, res, (x0, y0, 0.0), frame_id)
