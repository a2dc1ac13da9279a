"""Ground truth for evaluation: the world's true occupancy as a map_server map.

Uses rosshaun_navigation's one occupancy grid type and its map_server writer, so the file is
the same format SLAM's maps are saved in and can be compared cell by cell.
"""
import math

import numpy as np
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap, save_map

from .world import World, points_in_polygon


def true_occupancy(world: World, resolution: float = 0.05, min_height: float = 0.0, margin: float = 1.0,
                   bounds=None) -> OccupancyMap:
    """Rasterise the obstacles taller than ``min_height`` [m] (0: all of them; the scan height,
    0.38 m, gives what the scanner can see) into an OccupancyMap of the world's bounds plus
    ``margin``: occupied where an obstacle is, free elsewhere. Lines mark the cells they cross,
    polygons and circles are filled."""
    if not resolution > 0:
        raise ValueError(f"true_occupancy: resolution must be > 0, got {resolution!r}")
    xmin, ymin, xmax, ymax = bounds or world.bounds(margin)
    width = int(math.ceil((xmax - xmin) / resolution))
    height = int(math.ceil((ymax - ymin) / resolution))
    grid = OccupancyMap.empty(width, height, resolution, (xmin, ymin, 0.0), value=FREE)
    occupied = np.zeros((height, width), dtype=bool)

    def mark(points):
        col = np.floor((points[:, 0] - xmin) / resolution).astype(int)
        row = np.floor((points[:, 1] - ymin) / resolution).astype(int)
        ok = (col >= 0) & (col < width) & (row >= 0) & (row < height)
        occupied[row[ok], col[ok]] = True

    xs = xmin + (np.arange(width) + 0.5) * resolution
    ys = ymin + (np.arange(height) + 0.5) * resolution
    for o in world.obstacles:
        if o.height <= min_height:
            continue
        if o.is_circle:
            cx, cy = o.center
            c0, c1 = np.searchsorted(xs, [cx - o.radius - resolution, cx + o.radius + resolution])
            r0, r1 = np.searchsorted(ys, [cy - o.radius - resolution, cy + o.radius + resolution])
            gx, gy = np.meshgrid(xs[c0:c1], ys[r0:r1])
            occupied[r0:r1, c0:c1] |= (gx - cx) ** 2 + (gy - cy) ** 2 <= o.radius ** 2
            mark(np.array([[cx, cy]]))  # a trunk thinner than a cell still occupies its cell
            continue
        pts = np.vstack([o.points, o.points[:1]]) if o.closed else o.points
        for a, b in zip(pts[:-1], pts[1:]):
            n = max(2, int(math.ceil(np.hypot(*(b - a)) / (0.25 * resolution))) + 1)
            mark(a + np.linspace(0.0, 1.0, n)[:, None] * (b - a))
        if o.solid:
            lo, hi = o.points.min(axis=0), o.points.max(axis=0)
            c0, c1 = np.searchsorted(xs, [lo[0], hi[0]])
            r0, r1 = np.searchsorted(ys, [lo[1], hi[1]])
            gx, gy = np.meshgrid(xs[c0:c1], ys[r0:r1])
            inside = points_in_polygon(np.column_stack([gx.ravel(), gy.ravel()]), o.points)
            occupied[r0:r1, c0:c1] |= inside.reshape(gx.shape)
    grid.data[occupied] = OCCUPIED
    return grid


def save_true_map(world: World, basename: str, resolution: float = 0.05, min_height: float = 0.0) -> str:
    """Write ``basename``.yaml + ``basename``.pgm (map_server format, atomically); returns the YAML path."""
    return save_map(basename, true_occupancy(world, resolution, min_height))
