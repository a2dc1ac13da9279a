"""A per-particle hit/visit grid stored in copy-on-write tiles.

gmapping copies whole maps when it resamples; here a forked map shares every tile with its parent
and tiles are never changed in place: an update writes new arrays for just the tiles the scan
touched. Particles descending from a common ancestor therefore share everything that neither
has rescanned since, and memory grows with the explored area and the particles' divergence, not
with a fixed map extent. The map has no bounds: tiles appear wherever scans reach.

Cells are indexed globally: cell (row, col) covers
``[col * resolution, (col + 1) * resolution) x [row * resolution, (row + 1) * resolution)``
in the map frame.
"""
import numpy as np

from ..occupancy import FREE, OCCUPIED, UNKNOWN, OccupancyMap

TILE = 32  # cells per tile side


class Window:
    """A dense copy of a rectangle of tiles: ``hits`` and ``visits`` (float32, rows x cols) whose
    cell (0, 0) is global cell (row0, col0)."""

    __slots__ = ("row0", "col0", "hits", "visits")

    def __init__(self, row0, col0, hits, visits):
        self.row0, self.col0, self.hits, self.visits = row0, col0, hits, visits

    @property
    def shape(self):
        return self.hits.shape

    def occupied(self, threshold, min_hits=1):
        """Cells hit in more than ``threshold`` of their visits and at least ``min_hits`` times."""
        return (self.visits > 0) & (self.hits > threshold * self.visits) & (self.hits >= min_hits)


class TileMap:
    def __init__(self, resolution, tiles=None):
        self.resolution = float(resolution)
        # (tile_row, tile_col) -> float32 array (2, TILE, TILE): hits, visits. Never mutated.
        self._tiles = {} if tiles is None else tiles

    def fork(self):
        """A child map sharing all tiles with this one (O(number of tiles), no cell copied)."""
        return TileMap(self.resolution, dict(self._tiles))

    @property
    def tile_count(self):
        return len(self._tiles)

    def tile_ids(self):
        """ids of the tile arrays, to measure sharing between maps."""
        return {id(t) for t in self._tiles.values()}

    def window(self, row_min, col_min, row_max, col_max):
        """A Window covering at least global cells [row_min, row_max] x [col_min, col_max],
        aligned to tiles."""
        tr0, tc0 = row_min // TILE, col_min // TILE
        tr1, tc1 = row_max // TILE, col_max // TILE
        rows, cols = (tr1 - tr0 + 1) * TILE, (tc1 - tc0 + 1) * TILE
        block = np.zeros((2, rows, cols), dtype=np.float32)
        if (tr1 - tr0 + 1) * (tc1 - tc0 + 1) <= len(self._tiles):
            keys = ((tr, tc) for tr in range(tr0, tr1 + 1) for tc in range(tc0, tc1 + 1))
        else:
            keys = (k for k in self._tiles if tr0 <= k[0] <= tr1 and tc0 <= k[1] <= tc1)
        for tr, tc in keys:
            tile = self._tiles.get((tr, tc))
            if tile is not None:
                r, c = (tr - tr0) * TILE, (tc - tc0) * TILE
                block[:, r:r + TILE, c:c + TILE] = tile
        return Window(tr0 * TILE, tc0 * TILE, block[0], block[1])

    def window_around(self, xs, ys, margin):
        """The Window covering the points (xs, ys) (map frame, metres) plus ``margin`` metres."""
        res = self.resolution
        col_min = int(np.floor((np.min(xs) - margin) / res))
        col_max = int(np.floor((np.max(xs) + margin) / res))
        row_min = int(np.floor((np.min(ys) - margin) / res))
        row_max = int(np.floor((np.max(ys) + margin) / res))
        return self.window(row_min, col_min, row_max, col_max)

    def add(self, window, hit_cells, visit_cells):
        """Count hits and visits: ``hit_cells`` / ``visit_cells`` are flat indices into the
        window's cells (repeats count repeatedly); a hit also counts as a visit. Writes new tile
        arrays for the tiles whose cells changed."""
        rows, cols = window.shape
        hits = np.bincount(hit_cells, minlength=rows * cols).reshape(rows, cols)
        visits = np.bincount(visit_cells, minlength=rows * cols).reshape(rows, cols) + hits
        touched = visits.reshape(rows // TILE, TILE, cols // TILE, TILE).any(axis=(1, 3))
        new_hits = window.hits + hits
        new_visits = window.visits + visits
        tr0, tc0 = window.row0 // TILE, window.col0 // TILE
        for i, j in zip(*np.nonzero(touched)):
            r, c = i * TILE, j * TILE
            tile = np.empty((2, TILE, TILE), dtype=np.float32)
            tile[0] = new_hits[r:r + TILE, c:c + TILE]
            tile[1] = new_visits[r:r + TILE, c:c + TILE]
            self._tiles[(tr0 + int(i), tc0 + int(j))] = tile
        window.hits, window.visits = new_hits, new_visits

    def to_occupancy(self, occ_thresh=0.25, frame_id="map", min_hits=1):
        """The explored area as an OccupancyMap: -1 never seen, 100 if hits/visits > occ_thresh
        and the cell was hit at least ``min_hits`` times, else 0 (gmapping's rule with
        ``min_hits`` 1). None while nothing has been scanned."""
        if not self._tiles:
            return None
        keys = np.array(list(self._tiles.keys()))
        tr0, tc0 = keys.min(axis=0)
        tr1, tc1 = keys.max(axis=0)
        win = self.window(tr0 * TILE, tc0 * TILE, tr1 * TILE, tc1 * TILE)
        data = np.full(win.shape, UNKNOWN, dtype=np.int8)
        seen = win.visits > 0
        data[seen] = FREE
        data[win.occupied(occ_thresh, min_hits)] = OCCUPIED
        # Trim to the cells actually seen, so the published map is no larger than the explored area.
        rows = np.nonzero(seen.any(axis=1))[0]
        cols = np.nonzero(seen.any(axis=0))[0]
        if rows.size == 0:
            return None
        data = data[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
        res = self.resolution
        origin = ((win.col0 + cols[0]) * res, (win.row0 + rows[0]) * res, 0.0)
        return OccupancyMap(data, res, origin, frame_id)
