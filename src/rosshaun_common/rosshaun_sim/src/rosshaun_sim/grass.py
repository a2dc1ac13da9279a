"""Ground-truth grass state: a raster of the cells the blade disc has passed over while spinning.

Independent of the robot's own coverage map; used to judge coverage. Cells are square,
``resolution`` metres, covering the world's bounds; cell (row, col) has its centre at
``(origin_x + (col + 0.5) * res, origin_y + (row + 0.5) * res)`` (row 0 at the bottom, like a
nav_msgs/OccupancyGrid).
"""
import math

import numpy as np

from .world import points_in_polygon


class GrassRaster:
    def __init__(self, bounds, resolution: float = 0.05):
        if not resolution > 0:
            raise ValueError(f"GrassRaster: resolution must be > 0, got {resolution!r}")
        xmin, ymin, xmax, ymax = bounds
        self.resolution = float(resolution)
        self.origin = (float(xmin), float(ymin))
        self.width = int(math.ceil((xmax - xmin) / resolution))
        self.height = int(math.ceil((ymax - ymin) / resolution))
        self.cut = np.zeros((self.height, self.width), dtype=bool)
        self._last = None

    def cell_centers(self):
        """(ys, xs) 1-D arrays of the cell centre coordinates along rows and columns [m]."""
        r = self.resolution
        xs = self.origin[0] + (np.arange(self.width) + 0.5) * r
        ys = self.origin[1] + (np.arange(self.height) + 0.5) * r
        return ys, xs

    def cut_disc(self, x: float, y: float, radius: float):
        """Mark every cell whose centre lies within ``radius`` of (x, y)."""
        r = self.resolution
        c0 = max(int((x - radius - self.origin[0]) / r), 0)
        c1 = min(int((x + radius - self.origin[0]) / r) + 1, self.width)
        r0 = max(int((y - radius - self.origin[1]) / r), 0)
        r1 = min(int((y + radius - self.origin[1]) / r) + 1, self.height)
        if c0 >= c1 or r0 >= r1:
            return
        cx = self.origin[0] + (np.arange(c0, c1) + 0.5) * r - x
        cy = self.origin[1] + (np.arange(r0, r1) + 0.5) * r - y
        self.cut[r0:r1, c0:c1] |= (cy[:, None] ** 2 + cx[None, :] ** 2) <= radius * radius

    def cut_sweep(self, x: float, y: float, radius: float):
        """Cut at (x, y) and along the straight line from the previous call, so no cell is skipped
        however far the disc moved between steps."""
        if self._last is not None:
            lx, ly = self._last
            dist = math.hypot(x - lx, y - ly)
            if dist < 0.25 * self.resolution:
                return  # too little motion to reach a new cell centre; wait for more
            n = int(dist / (0.5 * self.resolution))
            for k in range(1, n + 1):
                f = k / (n + 1)
                self.cut_disc(lx + f * (x - lx), ly + f * (y - ly), radius)
        self.cut_disc(x, y, radius)
        self._last = (x, y)

    def lift(self):
        """The blade stopped: the next cut starts a new sweep."""
        self._last = None

    def polygon_mask(self, polygon: np.ndarray) -> np.ndarray:
        """Cells whose centre is inside ``polygon`` (n, 2)."""
        ys, xs = self.cell_centers()
        gx, gy = np.meshgrid(xs, ys)
        pts = np.column_stack([gx.ravel(), gy.ravel()])
        return points_in_polygon(pts, np.asarray(polygon, dtype=float)).reshape(self.height, self.width)

    def covered_fraction(self, polygon: np.ndarray, exclude=()) -> float:
        """Fraction of the cells inside ``polygon`` (minus the polygons in ``exclude``, e.g. no-go
        areas) that have been cut."""
        mask = self.polygon_mask(polygon)
        for p in exclude:
            mask &= ~self.polygon_mask(p)
        total = np.count_nonzero(mask)
        return float(np.count_nonzero(self.cut & mask)) / total if total else 0.0
