"""A LaserScan prepared for the filter: beam endpoints and free-space samples in base_link.

Readings follow REP 117 and gmapping: NaN, 0, -inf and readings below range_min carry no
information and are dropped; +inf and readings at or beyond the sensor's maxRange are
no-returns, marking free space up to maxUrange; readings beyond maxUrange are cropped there
(free space, no obstacle); the rest are obstacles at their range.
"""
from dataclasses import dataclass

import numpy as np

from .geometry import transform_points


@dataclass(frozen=True)
class PreparedScan:
    hit_points: np.ndarray    # (M, 2) endpoints of beams that hit an obstacle within maxUrange
    match_points: np.ndarray  # (M', 2) the hit points used for matching (every lskip+1-th)
    free_points: np.ndarray   # (P, 2) samples along every usable beam, before its endpoint
    beams: int                # beams in the scan
    dropped: int              # beams without information (NaN, 0, -inf, below range_min)
    no_return: int            # beams marking free space only


def prepare_scan(ranges, angle_min, angle_increment, range_min, range_max, laser_pose,
                 usable_range, max_range, resolution, lskip=0, free_margin=0.0) -> PreparedScan:
    """``laser_pose`` is the laser's (x, y, yaw) in base_link; an upside-down laser is expressed by
    a negative ``angle_increment`` (and mirrored ``angle_min``) by the caller. A beam that hits
    marks free space up to ``free_margin`` (at least half a cell) before its endpoint."""
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(r.size)
    with np.errstate(invalid="ignore"):
        informative = ~np.isnan(r) & (r > 0.0) & (r >= range_min)
        no_return = informative & ((r >= max_range) | (r > range_max) | np.isinf(r))
        cropped = informative & ~no_return & (r > usable_range)
    hit = informative & ~no_return & ~cropped
    length = np.where(hit, r, usable_range)
    length[~informative] = 0.0
    directions = np.stack([np.cos(angles), np.sin(angles)], axis=-1)

    hit_local = directions[hit] * length[hit, None]
    match_local = hit_local[:: lskip + 1]

    # Free samples every cell length (as many cells as a Bresenham line visits) from the laser
    # to half a cell (or free_margin) before the endpoint (to the end for beams without an
    # obstacle), so no sample falls in the obstacle's own cell, and with a margin as wide as the
    # range noise, none in the cells where the same surface's other endpoints fall.
    step = resolution
    end = np.where(hit, length - max(0.5 * resolution, free_margin), length)
    counts = np.where(informative, np.ceil(np.maximum(end, 0.0) / step), 0).astype(np.int64)
    total = int(counts.sum())
    beam = np.repeat(np.arange(r.size), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    distance = (np.arange(total) - first) * step
    free_local = directions[beam] * distance[:, None]

    return PreparedScan(
        hit_points=transform_points(laser_pose, hit_local),
        match_points=transform_points(laser_pose, match_local),
        free_points=transform_points(laser_pose, free_local),
        beams=int(r.size),
        dropped=int((~informative).sum()),
        no_return=int((no_return | cropped).sum()),
    )
