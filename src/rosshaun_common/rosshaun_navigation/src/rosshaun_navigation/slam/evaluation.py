"""Figures of merit for SLAM runs (benchmarks and tests): absolute trajectory error after a rigid
alignment, precision / recall of occupied cells against a true raster with a tolerance, and the
true cells a sensor could see from a route (the surfaces a map can contain at all)."""
import numpy as np
from scipy.ndimage import binary_dilation

from ..occupancy import FREE, OCCUPIED, OccupancyMap


def align_rigid(estimate, truth):
    """(rotation 2x2, translation 2) minimising sum |R e + t - g|^2 (Horn / Umeyama, no scale)."""
    e, g = np.asarray(estimate, dtype=float)[:, :2], np.asarray(truth, dtype=float)[:, :2]
    me, mg = e.mean(axis=0), g.mean(axis=0)
    u, _, vt = np.linalg.svd((g - mg).T @ (e - me))
    d = np.sign(np.linalg.det(u @ vt))
    rotation = u @ np.diag([1.0, d]) @ vt
    return rotation, mg - rotation @ me


def absolute_trajectory_error(estimate, truth):
    """RMSE [m] of positions after the best rigid alignment of ``estimate`` onto ``truth``
    (both (N, 2+) arrays of corresponding poses)."""
    e, g = np.asarray(estimate, dtype=float)[:, :2], np.asarray(truth, dtype=float)[:, :2]
    rotation, translation = align_rigid(e, g)
    residual = e @ rotation.T + translation - g
    return float(np.sqrt(np.mean(np.sum(residual ** 2, axis=1))))


def resample_to(grid: OccupancyMap, reference: OccupancyMap):
    """``grid``'s occupancy mask on ``reference``'s cells (same resolution, axis-aligned): cells
    outside ``grid`` are not occupied."""
    if abs(grid.resolution - reference.resolution) > 1e-9 or grid.origin[2] or reference.origin[2]:
        raise ValueError("maps must share resolution and be axis-aligned")
    out = np.zeros(reference.data.shape, dtype=bool)
    dc = int(round((grid.origin[0] - reference.origin[0]) / reference.resolution))
    dr = int(round((grid.origin[1] - reference.origin[1]) / reference.resolution))
    occ = grid.occupied()
    r0, c0 = max(dr, 0), max(dc, 0)
    r1, c1 = min(dr + grid.height, reference.height), min(dc + grid.width, reference.width)
    if r1 > r0 and c1 > c0:
        out[r0:r1, c0:c1] = occ[r0 - dr:r1 - dr, c0 - dc:c1 - dc]
    return out


def occupied_precision_recall(estimate: OccupancyMap, truth: OccupancyMap, tolerance_cells=1, observable=None):
    """(precision, recall) of occupied cells: a mapped occupied cell is right when a true one is
    within ``tolerance_cells`` (8-neighbourhood), a true one is found when a mapped one is.
    ``observable`` (a mask on ``truth``'s cells, e.g. from :func:`visible_cells`) restricts the
    recall to those true cells; precision always counts every true cell as right."""
    mapped = resample_to(estimate, truth)
    true_occ = truth.occupied()
    structure = np.ones((3, 3), dtype=bool)
    near_true = binary_dilation(true_occ, structure, iterations=tolerance_cells) if tolerance_cells else true_occ
    near_mapped = binary_dilation(mapped, structure, iterations=tolerance_cells) if tolerance_cells else mapped
    outside = estimate.occupied().sum() - mapped.sum()  # mapped obstacles off the true raster: wrong
    n_mapped = mapped.sum() + outside
    precision = float((mapped & near_true).sum() / n_mapped) if n_mapped else 0.0
    if observable is not None:
        true_occ = true_occ & observable
    recall = float((true_occ & near_mapped).sum() / true_occ.sum()) if true_occ.sum() else 0.0
    return precision, recall


def visible_cells(truth: OccupancyMap, poses, angles, max_range):
    """Mask of ``truth``'s occupied cells that are the first occupied cell along some ray from
    one of ``poses`` ((N, 3) sensor poses x, y, yaw in the raster's frame) at ``angles`` (sensor
    frame) within ``max_range``: the obstacle surfaces the sensor could see from there. Cells
    behind other obstacles (a wall behind a sofa, the sides of a counter standing against a
    wall) or never within range are not in it. Rays are marched in quarter-cell steps, 64 at a
    time (so a benchmark's peak memory stays the SLAM's own)."""
    occupied = truth.occupied()
    seen = np.zeros(occupied.shape, dtype=bool)
    steps = np.arange(0.0, max_range, 0.25 * truth.resolution)
    angles = np.asarray(angles, dtype=float)
    for x, y, yaw in np.asarray(poses, dtype=float).reshape(-1, 3):
        for start in range(0, angles.size, 64):
            a = yaw + angles[start:start + 64]
            c, r = truth.world_to_cell(x + np.cos(a)[:, None] * steps, y + np.sin(a)[:, None] * steps)
            inside = truth.in_bounds(c, r)
            hit = np.zeros(c.shape, dtype=bool)
            hit[inside] = occupied[r[inside], c[inside]]
            rays = np.nonzero(hit.any(axis=1))[0]
            first = hit[rays].argmax(axis=1)
            seen[r[rays, first], c[rays, first]] = True
    return seen


def rasterize(segments, circles, resolution, origin, width, height):
    """A true raster: cells crossed by ``segments`` (S, 4: x0 y0 x1 y1) or by the outlines of
    ``circles`` (C, 3: cx cy r) are occupied, all others free."""
    grid = OccupancyMap.empty(width, height, resolution, origin, value=FREE)

    def mark(xs, ys):
        c, r = grid.world_to_cell(xs, ys)
        ok = grid.in_bounds(c, r)
        grid.data[r[ok], c[ok]] = OCCUPIED

    for x0, y0, x1, y1 in np.asarray(segments, dtype=float).reshape(-1, 4):
        n = int(np.ceil(np.hypot(x1 - x0, y1 - y0) / (0.25 * resolution))) + 1
        mark(np.linspace(x0, x1, n), np.linspace(y0, y1, n))
    for cx, cy, radius in np.asarray(circles, dtype=float).reshape(-1, 3):
        n = max(int(np.ceil(2 * np.pi * radius / (0.25 * resolution))), 8)
        a = np.linspace(0, 2 * np.pi, n, endpoint=False)
        mark(cx + radius * np.cos(a), cy + radius * np.sin(a))
    return grid
