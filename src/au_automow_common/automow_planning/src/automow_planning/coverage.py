"""``cutting_coverage``'s core (no ROS): a grid of where the blade disc has been while on.

Cells follow nav_msgs/OccupancyGrid through rosshaun_navigation's OccupancyMap: -1 outside the
cut area, 0 cut area not yet cut, 100 cut (inside or, if the disc strayed, outside the cut area).
The covered fraction is counted over the cut area's cells only.
"""
import math

import numpy as np

from automow_maps.geometry import contains_points
from rosshaun_navigation.occupancy import OccupancyMap

CUT = 100
UNCUT = 0
OUTSIDE = -1


class CoverageGrid:
    def __init__(self, cut_area, radius, resolution=0.05, margin=0.5, frame_id="map"):
        minx, miny, maxx, maxy = cut_area.bounds
        minx, miny = minx - margin, miny - margin
        width = int(math.ceil((maxx + margin - minx) / resolution))
        height = int(math.ceil((maxy + margin - miny) / resolution))
        self.grid = OccupancyMap.empty(width, height, resolution, (minx, miny, 0.0), OUTSIDE, frame_id)
        xs = minx + (np.arange(width) + 0.5) * resolution
        ys = miny + (np.arange(height) + 0.5) * resolution
        self._cx, self._cy = np.meshgrid(xs, ys)
        self.in_cut_area = contains_points(cut_area, self._cx, self._cy)
        self.cut = np.zeros((height, width), dtype=bool)
        self.radius = float(radius)

    def mark_segment(self, p0, p1):
        """The disc swept from centre ``p0`` to centre ``p1`` (a capsule) is cut."""
        (x0, y0), (x1, y1) = p0, p1
        res = self.grid.resolution
        ox, oy, _ = self.grid.origin
        r = self.radius
        c0 = max(0, int(math.floor((min(x0, x1) - r - ox) / res)))
        c1 = min(self.grid.width, int(math.ceil((max(x0, x1) + r - ox) / res)) + 1)
        r0 = max(0, int(math.floor((min(y0, y1) - r - oy) / res)))
        r1 = min(self.grid.height, int(math.ceil((max(y0, y1) + r - oy) / res)) + 1)
        if c0 >= c1 or r0 >= r1:
            return
        px, py = self._cx[r0:r1, c0:c1], self._cy[r0:r1, c0:c1]
        dx, dy = x1 - x0, y1 - y0
        length2 = dx * dx + dy * dy
        if length2 > 0.0:
            t = np.clip(((px - x0) * dx + (py - y0) * dy) / length2, 0.0, 1.0)
        else:
            t = 0.0
        near = np.hypot(px - (x0 + t * dx), py - (y0 + t * dy)) <= r
        self.cut[r0:r1, c0:c1] |= near

    def centres(self, cells) -> np.ndarray:
        """The (x, y) centres of the cells of mask ``cells``, N x 2 in row-major order."""
        return np.column_stack([self._cx[cells], self._cy[cells]])

    def cells_in(self, area) -> np.ndarray:
        """A mask of the cells whose centres lie in ``area`` (a shapely area)."""
        return contains_points(area, self._cx, self._cy)

    def covered_fraction(self, cells=None) -> float:
        """The cut share of ``cells`` (a mask, e.g. ``cells_in``; default: the cut area's cells)."""
        cells = self.in_cut_area if cells is None else cells
        total = int(cells.sum())
        return float((self.cut & cells).sum()) / total if total else 0.0

    def to_map(self) -> OccupancyMap:
        out = self.grid.copy()
        data = np.full(self.cut.shape, OUTSIDE, dtype=np.int8)
        data[self.in_cut_area] = UNCUT
        data[self.cut] = CUT
        out.data = data
        return out
