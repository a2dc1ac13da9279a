"""Ring spurs: arcs close round a small island (a trunk), driven in along a tangent and backed
out along another (no ROS).

The mowing domain keeps base_link the turn radius plus the clearance off every obstacle, and the
plan's island rings (``plan.island_laps``) need a tangent way in and out that reaches it: by a
trunk near the lawn's edge (small_lawn's, 0.2 m inside the safety zone's edge) no such way
exists, and what the straight spurs (``spur.py``) leave is a ring round the trunk, widest where
they head at it. A ring spur follows an arc of the ring that keeps the body's side
``clearance`` off the island's convex hull: the robot drives forward along the tangent at the
arc's first point from a disc point of the domain (a straight leg, the trunk beside it, never
ahead), along the arc, stops, and backs straight out along the tangent at its last point until
the disc is in the domain again (move_base's straight reverse leg). The body comes near the trunk
only beside it; it never turns in place there.

``plan_ring_spurs`` picks them greedily over the uncut cells of a coverage raster, each arc the
one (first and last point, direction) cutting most of what is still uncut, until none cuts
``min_area``.
"""
import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np
from shapely.prepared import prep

from automow_maps.geometry import grow, polygons_of, shrink
from automow_planning.detour import TREE_RADIUS
from automow_planning.plan import (EDGE_EPS, Cutter, Footprint, _BaseCheck, _discs, _resampled_ring, _TangentLeads,
                                   _true_runs)

RING_STEP = 0.04     # [m] between the ring's points
MIN_ARC_POINTS = 3   # shorter arcs are a straight spur's job


@dataclass(frozen=True)
class RingSpur:
    entry: Tuple[float, float]             # disc centre where it starts (in the mowing domain)
    arc: Tuple[Tuple[float, float], ...]   # disc centres along the arc, the first where the lead meets it
    yaws: Tuple[float, ...]                # [rad] the robot's heading at each arc point
    exit: Tuple[float, float]              # disc centre it is backed out to (in the mowing domain)
    area: float                            # [m^2] of the uncut cells it cuts (when it was chosen)

    @property
    def length(self) -> float:
        pts = np.asarray((self.entry,) + self.arc + (self.exit,))
        return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def _capsule_mask(cells, a, b, r):
    """Which cells (N x 2) lie within ``r`` of segment a-b."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = b - a
    n = float(d @ d)
    t = np.clip(((cells - a) @ d) / n, 0.0, 1.0) if n > 1e-12 else np.zeros(len(cells))
    return np.hypot(*(cells - (a + t[:, None] * d)).T) < r


def small_islands(obstacles, safety, side, max_radius=TREE_RADIUS):
    """Convex hulls of the obstacles the body (``side`` = half width + clearance) cannot pass
    between, lying in ``safety``, whose outline is within ``max_radius`` of their centre."""
    if obstacles is None or obstacles.is_empty:
        return []
    out = []
    for group in polygons_of(grow(obstacles, side)):
        hull = obstacles.intersection(group).convex_hull
        if hull.is_empty or not hull.within(safety):
            continue
        centre = np.asarray(hull.centroid.coords[0])
        if np.hypot(*(np.asarray(hull.exterior.coords) - centre).T).max() <= max_radius:
            out.append(hull)
    return out


def _arc_candidates(hull, cells, domain, safety, obstacles, footprint: Footprint, cutter: Cutter, clearance):
    """[(entry, arc discs, arc yaws, exit, covered mask over ``cells``)] for every arc of the ring
    round ``hull`` (both directions) whose first and last points have tangent leads from and to
    the domain."""
    side = footprint.half_width + clearance
    ring = _resampled_ring(grow(hull, side).exterior.coords, RING_STEP)
    tangents = np.roll(ring, -1, axis=0) - np.roll(ring, 1, axis=0)
    tangents /= np.hypot(tangents[:, 0], tangents[:, 1])[:, None]
    check = _BaseCheck(safety, obstacles, side)
    leads = _TangentLeads(cutter, check, prep(shrink(domain, EDGE_EPS)))
    ok = np.array([check.point_ok(p) for p in ring])
    r = cutter.radius
    out = []
    for sign in (1.0, -1.0):
        for run in _true_runs(ok):
            order = run if sign > 0 else run[::-1]
            base, tang = ring[order], tangents[order] * sign
            discs = _discs(base, tang, cutter)
            lead = [leads.way_in(p, t) for p, t in zip(base, tang)]
            lead = [None if w is None else w[0][0] for w in lead]
            lead_cover = [None if e is None else _capsule_mask(cells, e, d, r) for e, d in zip(lead, discs)]
            seg_cover = [_capsule_mask(cells, discs[k], discs[k + 1], r) for k in range(len(discs) - 1)]
            yaws = np.arctan2(tang[:, 1], tang[:, 0])
            for i in range(len(order)):
                if lead[i] is None:
                    continue
                covered = lead_cover[i].copy()
                for j in range(i + 1, len(order)):
                    covered |= seg_cover[j - 1]
                    if lead[j] is None or j - i + 1 < MIN_ARC_POINTS:
                        continue
                    out.append((lead[i], discs[i:j + 1], yaws[i:j + 1], lead[j], covered | lead_cover[j]))
    return out


def plan_ring_spurs(uncut_xy, cell_area, domain, safety, obstacles, footprint: Footprint, cutter: Cutter, clearance,
                    min_area, max_radius=TREE_RADIUS) -> List[RingSpur]:
    """Ring spurs over the uncut cells (centres ``uncut_xy``, N x 2, each ``cell_area``) round
    every small island (``small_islands``), each cutting at least ``min_area`` not cut before
    it, the body's side ``clearance`` off the island's hull; in the order chosen (most first)."""
    uncut_xy = np.asarray(uncut_xy, float).reshape(-1, 2)
    if not len(uncut_xy) or obstacles is None or obstacles.is_empty:
        return []
    side = footprint.half_width + clearance
    reach = side + cutter.offset + cutter.radius + 0.05
    chosen = []
    for hull in small_islands(obstacles, safety, side, max_radius):
        near = np.hypot(*(uncut_xy - np.asarray(hull.centroid.coords[0])).T) <= reach + max_radius
        if near.sum() * cell_area < min_area:
            continue
        cells = uncut_xy[near]
        candidates = _arc_candidates(hull, cells, domain, safety, obstacles, footprint, cutter, clearance)
        remaining = np.ones(len(cells), bool)
        while candidates:
            gains = np.array([int((cov & remaining).sum()) for *_, cov in candidates])
            # of equal gains the shortest arc
            best = max(range(len(candidates)), key=lambda k: (gains[k], -len(candidates[k][1])))
            if gains[best] * cell_area < min_area:
                break
            entry, discs, yaws, exit_, covered = candidates.pop(best)
            chosen.append(RingSpur(tuple(map(float, entry)), tuple(tuple(map(float, d)) for d in discs),
                                   tuple(float(y) for y in yaws), tuple(map(float, exit_)),
                                   float(gains[best] * cell_area)))
            remaining &= ~covered
    return chosen
