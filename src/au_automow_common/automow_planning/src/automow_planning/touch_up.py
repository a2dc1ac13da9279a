"""The touch-up pass (no ROS): short passes over what the coverage map still shows uncut.

After the planned mow the robot's own coverage map (``cutting_coverage``) has holes: strips
between lanes where the localization jumped, stretches where the blade interlock stopped the
blade (localization too uncertain, the disc swung out of the cut area), waypoints skipped.
``plan_touch_up`` turns the uncut cells into patches and plans a pass, or a few parallel ones,
along each patch's long axis, joined nearest-first by transits inside the mowing domain, so a
second run over the lawn costs what is left, not the whole plan again.

A patch narrower than the lane spacing gets one pass down its middle; a wider one gets passes a
lane spacing apart. A pass whose line leaves the mowing domain (a strip along the cut area's
edge, where the disc centre cannot go) is moved across, up to a disc radius, to the nearest
line that lies in it. Patches the disc cannot reach at all are left out (see ``cuttable_area``
in the coverage count). Where the transit router finds no way, the touch-up goes along a way the
robot has driven already (``ways``: the plan's disc path), so that ground the plan reached past a
narrow passage (a tree in a strip, which only the plan's ring round it passes) stays reachable.
The last round may add spurs (``spur.py``: driven straight in, backed out along the same line)
at a clearance of their own into what no pass reaches, the rings round trunks and shrubs.
"""
import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np
from shapely.geometry import LineString, Polygon, box

from scipy import ndimage

from automow_maps.geometry import polygons_of, shrink
from automow_planning.coverage import CUT, UNCUT, CoverageGrid
from automow_planning.plan import (EDGE_EPS, Cutter, Footprint, Plan, PlannerParams, _BaseCheck, _u_turn,
                                   cuttable_area, obstacles_from_map, planning_ground, read_ranged_params,
                                   reachable_area, turn_start_base, waypoints_along)
from automow_planning.ring import plan_ring_spurs
from automow_planning.spur import order_spurs, plan_spurs
from automow_planning.spur import uncut_patches as spur_patches
from rosshaun_navigation.occupancy import FREE, OCCUPIED

SHIFT_STEP = 0.005   # [m] steps in which a pass outside the domain is moved across towards it
MIN_PASS = 0.05      # [m] the shortest pass: a spot is driven over, not visited


@dataclass(frozen=True)
class TouchUpParams:
    """The touch-up pass's parameters. ``from_params(get)`` reads and validates them."""

    touch_up_passes: int = 1         # ~touch_up_passes: touch-up rounds after the plan (0: none)
    touch_up_min_area: float = 0.01  # ~touch_up_min_area [m^2]: uncut patches smaller are left
    touch_up_extend: float = 0.05    # ~touch_up_extend [m]: a pass runs on this far past its patch
    # ~touch_up_spur_min_area [m^2]: the last round plans spurs (driven straight in, backed out)
    # that cut at least this much of what its passes cannot reach; 0: none
    touch_up_spur_min_area: float = 0.0
    # ~touch_up_spur_clearance [m]: those spurs' body clearance to an occupied map cell
    touch_up_spur_clearance: float = 0.15
    # ~touch_up_spur_rounds: how many of the last rounds plan spurs (1: the last only); a later
    # round's passes and spurs then go over what an earlier round's spurs missed
    touch_up_spur_rounds: int = 1
    # ~touch_up_ring_clearance [m]: the spur rounds first drive ring spurs (ring.py: in along a
    # tangent, along an arc round a small island, backed out along the arc's end tangent) with the
    # body's side this far off the island's hull; 0: none
    touch_up_ring_clearance: float = 0.0

    _RANGES = {"touch_up_passes": (0, 10), "touch_up_min_area": (0.0, 100.0), "touch_up_extend": (0.0, 1.0),
               "touch_up_spur_min_area": (0.0, 100.0), "touch_up_spur_clearance": (0.0, 2.0),
               "touch_up_spur_rounds": (1, 10), "touch_up_ring_clearance": (0.0, 2.0)}

    @classmethod
    def from_params(cls, get):
        return read_ranged_params(cls, get)

    def spurs_in_round(self, round_number: int) -> bool:
        """Whether touch-up round ``round_number`` (1 = the first) plans spurs."""
        return (self.touch_up_spur_min_area > 0.0
                and round_number > self.touch_up_passes - self.touch_up_spur_rounds)


@dataclass
class Patch:
    """One connected piece of uncut ground and the passes (disc centre segments) planned over it,
    side by side across the patch, each driven the other way than the one before (a zigzag)."""

    area: float                                   # [m^2]
    passes: List[Tuple[Tuple[float, float], Tuple[float, float]]]
    angle: float = 0.0                            # [rad] the passes' direction (the first one's)


def uncut_patches(coverage_map, min_area: float) -> List[Polygon]:
    """The connected uncut areas of a coverage map (``CoverageGrid.to_map``: 0 = uncut) at least
    ``min_area`` large, as polygons in the map's frame (the cells' union, as ``obstacles_from_map``
    makes it of occupied ones)."""
    uncut = coverage_map.copy()
    uncut.data = np.where(np.asarray(coverage_map.data) == UNCUT, OCCUPIED, FREE).astype(np.int8)
    return [p for p in polygons_of(obstacles_from_map(uncut, OCCUPIED)) if p.area >= min_area - 1e-9]


def _long_axis(patch: Polygon) -> float:
    """The direction [rad] of the longer side of the patch's minimum rotated rectangle."""
    corners = list(patch.minimum_rotated_rectangle.exterior.coords)
    if len(corners) < 4:
        return 0.0
    (x0, y0), (x1, y1), (x2, y2) = corners[:3]
    if math.hypot(x1 - x0, y1 - y0) >= math.hypot(x2 - x1, y2 - y1):
        return math.atan2(y1 - y0, x1 - x0)
    return math.atan2(y2 - y1, x2 - x1)


def patch_passes(patch: Polygon, domain, cutter: Cutter, spacing: float, extend: float):
    """Disc-centre segments [(a, b)] in the map frame that together sweep ``patch``: parallel to
    its long axis, ``spacing`` apart, centred on it, in order across it and in alternating
    directions (a zigzag, the first along ``angle``); each clipped to ``domain`` (where the disc
    centre may go), moved across by up to a disc radius where its line misses the domain.
    Returns (passes, angle)."""
    angle = _long_axis(patch)
    c, s = math.cos(angle), math.sin(angle)

    def to_local(x, y):
        return c * x + s * y, -s * x + c * y

    def to_map(u, v):
        return c * u - s * v, s * u + c * v

    local = Polygon([to_local(x, y) for x, y in patch.exterior.coords],
                    [[to_local(x, y) for x, y in ring.coords] for ring in patch.interiors])
    u0, v0, u1, v1 = local.bounds
    n = max(1, int(math.ceil((v1 - v0) / spacing - 1e-9)))
    centre = 0.5 * (v0 + v1)
    passes = []
    for k in range(n):
        v = centre + (k - 0.5 * (n - 1)) * spacing
        band = local.intersection(box(u0 - 1.0, v - cutter.radius, u1 + 1.0, v + cutter.radius))
        if band.is_empty:
            continue
        a, _, b, _ = band.bounds
        a, b = a - extend, b + extend
        if b - a < MIN_PASS:
            a, b = 0.5 * (a + b) - 0.5 * MIN_PASS, 0.5 * (a + b) + 0.5 * MIN_PASS
        best = None
        for j in range(int(cutter.radius / SHIFT_STEP) + 1):
            for shift in ((0.0,) if j == 0 else (j * SHIFT_STEP, -j * SHIFT_STEP)):
                line = LineString([to_map(a, v + shift), to_map(b, v + shift)])
                pieces = [p for p in _lines_of(line.intersection(domain)) if p.length >= MIN_PASS]
                if pieces:
                    longest = max(pieces, key=lambda p: p.length)
                    if best is None or longest.length > best.length + SHIFT_STEP:
                        best = longest
            if best is not None and best.length >= 0.5 * (b - a):
                break
        if best is not None:
            (ax, ay), (bx, by) = best.coords[0], best.coords[-1]
            passes.append(((ax, ay), (bx, by)) if len(passes) % 2 == 0 else ((bx, by), (ax, ay)))
    return passes, angle


def _lines_of(geom):
    if geom.is_empty:
        return []
    if isinstance(geom, LineString):
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if isinstance(g, LineString)]


class _ViaDrivenWays:
    """Transits: the router's way, else one along a way the robot has driven (a polyline of
    disc centres, drivable either way): from ``a`` onto it, along it, and off it to ``b``, where
    the three add up shortest. The router's mowing domain keeps the turning circle off every
    obstacle and its grid loses passages a few cells wide; in session 7's demo the robot ended
    the plan beyond the tree in the lawn's narrow south strip, which only the plan's ring round
    the tree passes, and the touch-up reached 8 of its 82 patches."""

    def __init__(self, router, ways):
        self._router = router
        self._ways = [np.asarray(way, dtype=float) for way in ways if len(way) >= 2]

    def route(self, a, b):
        found = self._router.route(a, b)
        if found is not None:
            return found
        best = None   # (cost, way, i, j): onto the way at vertex i, off it at vertex j
        for way in self._ways:
            onto = self._router.costs([a], way)[0]
            off = self._router.costs([b], way)[0]   # transits are the same both ways
            along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(way, axis=0).T))])
            # off at j >= i: (onto[i] - along[i]) + (along[j] + off[j]), the first term's prefix minimum
            enter = onto - along
            cost = np.minimum.accumulate(enter) + off + along
            j = int(np.argmin(cost))
            if np.isfinite(cost[j]) and (best is None or cost[j] < best[0]):
                best = (float(cost[j]), way, int(np.argmin(enter[:j + 1])), j)
            # off at j <= i: (onto[i] + along[i]) + (off[j] - along[j])
            leave = off - along
            cost = onto + along + np.minimum.accumulate(leave)
            i = int(np.argmin(cost))
            if np.isfinite(cost[i]) and (best is None or cost[i] < best[0]):
                best = (float(cost[i]), way, i, int(np.argmin(leave[:i + 1])))
        if best is None:
            return None
        _, way, i, j = best
        onto_way, off_way = self._router.route(a, tuple(way[i])), self._router.route(tuple(way[j]), b)
        if onto_way is None or off_way is None:
            return None
        stretch = way[i:j + 1] if i <= j else way[j:i + 1][::-1]
        return onto_way[:-1] + [tuple(map(float, q)) for q in stretch] + off_way[1:]


def plan_touch_up(zones_safety, zones_cut, coverage_map, cutter: Cutter, params: PlannerParams = PlannerParams(),
                  touch_up: TouchUpParams = TouchUpParams(), obstacles=None, start=None,
                  footprint: Footprint = None, ways=(), spurs=False):
    """The touch-up plan over ``coverage_map``'s uncut patches (same zones, obstacles and
    parameters as ``plan_mow``), nearest patch first from ``start`` (disc centre), each patch's
    passes joined by U-turns where they fit, transits along ``ways`` (disc-centre polylines the
    robot has driven, e.g. the plan's ``disc_path``) where the router finds none. With
    ``spurs`` (and ``touch_up_spur_min_area`` > 0), spurs at ``touch_up_spur_clearance`` follow
    the passes (``_touch_up_spurs``). Returns the Plan (``n_cells`` = patches driven,
    ``n_lanes`` = their passes, ``spurs``, ``skipped_cells`` = (patch, area) that the disc
    cannot reach or no transit reaches) and the patches (a patch's part out of the disc's reach
    is a patch without passes)."""
    spacing, footprint, obstacles, domain, router = planning_ground(zones_safety, zones_cut, cutter, params,
                                                                    obstacles, footprint)
    router = _ViaDrivenWays(router, ways)
    reachable = reachable_area(domain, cutter)
    patches = []
    for index, polygon in enumerate(uncut_patches(coverage_map, touch_up.touch_up_min_area)):
        parts = [part for part in polygons_of(polygon.intersection(reachable))
                 if part.area >= 0.25 * touch_up.touch_up_min_area]
        for part in parts:
            passes, angle = patch_passes(part, domain, cutter, spacing, touch_up.touch_up_extend)
            patches.append(Patch(part.area, passes, angle))
        out_of_reach = polygon.area - sum(part.area for part in parts)
        if out_of_reach > 0.25 * touch_up.touch_up_min_area:
            patches.append(Patch(out_of_reach, []))

    base_check = _BaseCheck(zones_safety, obstacles if obstacles is not None else Polygon(), params.body_clearance)
    pending = {i: _zigzag_variants(patch, cutter, spacing, footprint, base_check)
               for i, patch in enumerate(patches) if patch.passes}
    path, kinds, fixed_yaw = [], [], {}
    here = tuple(start) if start is not None else (patches[min(pending)].passes[0][0] if pending else None)
    done = set()
    for index, choice in _patch_order(pending, here):
        passes, joins = pending[index][choice]
        route = router.route(here, passes[0][0])
        if route is None and not path:
            route = [here, passes[0][0]]   # the robot stands outside the domain: move_base gets it in
        if route is None:
            continue
        if not path:
            path.append(tuple(route[0]))
            kinds.append("transit")
        for q in route[1:]:
            path.append(tuple(q))
            kinds.append("transit")
        for k, (a, b) in enumerate(passes):
            if k > 0:
                turn = joins[k - 1]
                if turn is not None:
                    fixed_yaw[len(path) - 1] = math.atan2(passes[k - 1][1][1] - passes[k - 1][0][1],
                                                          passes[k - 1][1][0] - passes[k - 1][0][0])
                    for disc, yaw in turn:
                        fixed_yaw[len(path)] = yaw
                        path.append(tuple(disc))
                        kinds.append("turn")
                else:
                    way = router.route(path[-1], a)
                    if way is None:
                        break
                    for q in way[1:]:
                        path.append(tuple(q))
                        kinds.append("transit")
            path.append(tuple(b))
            kinds.append("lane")
        here = path[-1]
        done.add(index)
    rings, chosen = [], []
    if spurs and touch_up.touch_up_spur_min_area > 0.0 and (path or here is not None):
        rings, chosen = _touch_up_spurs(path or [here], coverage_map, zones_safety, zones_cut, domain, obstacles,
                                        cutter, footprint, params, touch_up)
    if (rings or chosen) and not path:
        path.append(tuple(here))
        kinds.append("transit")
    driven_rings = 0
    for spur in rings:
        route = router.route(path[-1], spur.entry)
        if route is None and len(path) == 1:
            route = [path[0], spur.entry]
        if route is None:
            continue
        for q in route[1:]:
            path.append(tuple(q))
            kinds.append("transit")
        # in along the first point's tangent (a straight leg), along the arc, backed out along
        # the last point's tangent facing the way it drove
        fixed_yaw[len(path) - 1] = spur.yaws[0]
        for k, (disc, yaw) in enumerate(zip(spur.arc, spur.yaws)):
            fixed_yaw[len(path)] = yaw
            path.append(tuple(disc))
            kinds.append("lane" if k == 0 else "ring")
        fixed_yaw[len(path)] = spur.yaws[-1]
        path.append(tuple(spur.exit))
        kinds.append("reverse")
        driven_rings += 1
    for spur in chosen:
        route = router.route(path[-1], spur.entry)
        if route is None and len(path) == 1:
            route = [path[0], spur.entry]   # from outside the domain, as to the first patch
        if route is None:
            continue
        for q in route[1:]:
            path.append(tuple(q))
            kinds.append("transit")
        fixed_yaw[len(path) - 1] = spur.heading
        fixed_yaw[len(path)] = spur.heading
        path.append(tuple(spur.end))
        kinds.append("lane")
        fixed_yaw[len(path)] = spur.heading
        path.append(tuple(spur.entry))
        kinds.append("reverse")
    skipped = [(index, patch.area) for index, patch in enumerate(patches) if index not in done]
    waypoints, path = waypoints_along(path, kinds, cutter, fixed_yaw) if path else ([], [])
    plan = Plan(waypoints=waypoints, disc_path=path, domain=domain, lane_angle=0.0, spacing=spacing,
                n_cells=len(done), n_lanes=sum(len(p.passes) for i, p in enumerate(patches) if i in done),
                skipped_cells=sorted(skipped), spurs=len(chosen), ring_spurs=driven_rings)
    return plan, patches


def _touch_up_spurs(disc_path, coverage_map, zones_safety, zones_cut, domain, obstacles, cutter: Cutter,
                    footprint: Footprint, params: PlannerParams, touch_up: TouchUpParams):
    """Ring spurs (``ring.plan_ring_spurs``, with ``touch_up_ring_clearance`` > 0) and then
    spurs (``spur.plan_spurs``), each nearest first from the path's end, over the uncut cells of
    ``coverage_map`` that ``disc_path``'s swaths leave and no disc of ``domain`` reaches, in the
    cuttable area at the spurs' (or the rings', if smaller) clearance: the rings round trunks and
    shrubs and the dead ends that passes, kept the plan's clearance plus the turning circle off
    every obstacle, cannot cut. Returns (ring spurs, spurs)."""
    clearance = touch_up.touch_up_spur_clearance
    ring_clearance = touch_up.touch_up_ring_clearance
    obstacles = obstacles if obstacles is not None else Polygon()
    grid = CoverageGrid(cuttable_area(zones_cut, obstacles, cutter, footprint,
                                      min(clearance, ring_clearance) if ring_clearance > 0.0 else clearance),
                        cutter.radius, coverage_map.resolution)
    for a, b in zip(disc_path[:-1], disc_path[1:]):
        grid.mark_segment(a, b)
    # the robot's own map: what it shows cut is cut; the passes' reach is theirs
    grid.cut |= _cells_cut_in(coverage_map, grid) | grid.cells_in(reachable_area(domain, cutter))
    cell_area = coverage_map.resolution ** 2
    rings = []
    if ring_clearance > 0.0:
        patches = spur_patches(grid.cut, grid.in_cut_area)
        if patches.any():
            rings = plan_ring_spurs(grid.centres(patches), cell_area, domain, zones_safety, obstacles, footprint,
                                    cutter, ring_clearance, touch_up.touch_up_spur_min_area)
            rings = order_spurs(rings, disc_path[-1])
            for ring in rings:
                way = (ring.entry,) + ring.arc + (ring.exit,)
                for a, b in zip(way[:-1], way[1:]):
                    grid.mark_segment(a, b)
    patches = spur_patches(grid.cut, grid.in_cut_area)
    if not patches.any():
        return rings, []
    labels, _ = ndimage.label(patches)
    disc_free = shrink(zones_cut, cutter.radius + params.tracking_margin + EDGE_EPS)
    chosen = plan_spurs(grid.centres(patches), cell_area, domain, disc_free, zones_safety,
                        _BaseCheck(zones_safety, obstacles, clearance), obstacles, footprint, cutter, clearance,
                        0.0, touch_up.touch_up_spur_min_area, params.spur_max_length, labels[patches])
    return rings, order_spurs(chosen, rings[-1].exit if rings else disc_path[-1])


def _cells_cut_in(coverage_map, grid):
    """Which of ``grid``'s cells ``coverage_map`` shows cut (the map cell under each centre)."""
    xy = grid.centres(np.ones(grid.cut.shape, dtype=bool))
    col, row = coverage_map.world_to_cell(xy[:, 0], xy[:, 1])
    inside = coverage_map.in_bounds(col, row)
    cut = np.zeros(len(xy), dtype=bool)
    cut[inside] = np.asarray(coverage_map.data)[row[inside], col[inside]] == CUT
    return cut.reshape(grid.cut.shape)


def _zigzag_variants(patch: Patch, cutter: Cutter, spacing: float, footprint: Footprint, base_check):
    """The ways to drive a patch's passes: first to last or last to first, each pass turned round
    or not (the zigzag kept), as [(passes [(a, b)], joins)], where joins[k] is the U-turn
    [(disc, yaw)] from pass k's end into pass k + 1 (``plan._u_turn``: on without stopping) or
    None where it does not fit (base_link out of the safety zone or the body's sweep too near an
    obstacle): that join is a transit with turns in place."""
    variants = []
    for order in (patch.passes, patch.passes[::-1]):
        for flipped in (False, True):
            passes = [((b, a) if flipped else (a, b)) for a, b in order]
            joins = [_u_turn_between(p, q, cutter, spacing, footprint, base_check) for p, q in zip(passes, passes[1:])]
            variants.append((passes, joins))
    return variants


def _u_turn_between(first, second, cutter: Cutter, spacing: float, footprint: Footprint, base_check):
    """The U-turn from the end of pass ``first`` into pass ``second`` (the neighbouring line, the
    other way), or None if the lines are not a spacing apart or it does not fit."""
    (ax, ay), (bx, by) = first
    angle = math.atan2(by - ay, bx - ax)
    c, s = math.cos(angle), math.sin(angle)

    def to_local(p):
        return c * p[0] + s * p[1], -s * p[0] + c * p[1]

    def to_map(p):
        return c * p[0] - s * p[1], s * p[0] + c * p[1]

    end, nxt, nxt_end = to_local(first[1]), to_local(second[0]), to_local(second[1])
    if nxt_end[0] >= nxt[0] or abs(abs(nxt[1] - end[1]) - spacing) > 0.25 * spacing:
        return None   # not driven back, or not the neighbouring line
    turn = _u_turn(end, nxt, 1.0, cutter)
    bases = [to_map(base) for _, _, base in turn]
    start_base = to_map(turn_start_base(end, 1.0, cutter))
    if not all(base_check.sweep_ok(p, q, footprint) for p, q in zip([start_base] + bases[:-1], bases)):
        return None
    way = [(to_map(disc), yaw + angle) for disc, yaw, _ in turn]
    way[-1] = (tuple(second[0]), way[-1][1])
    return way


def _patch_order(variants, start):
    """The order to drive the patches in: [(patch index, variant index)], nearest way in first,
    then improved by 2-opt (reversing a run of patches drives each of them the other way round)
    on the straight distances from one patch's way out to the next one's way in."""
    def entry(item):
        return variants[item[0]][item[1]][0][0][0]

    def exit_(item):
        return variants[item[0]][item[1]][0][-1][1]

    def reverse(item):
        # variant 2 * r + f (r: passes last to first, f: each pass turned round) driven backwards
        r, f = divmod(item[1], 2)
        return item[0], 2 * (1 - r) + (1 - f)

    order, here, left = [], start, set(variants)
    while left:
        item = min(((i, v) for i in left for v in range(len(variants[i]))), key=lambda iv: math.dist(here, entry(iv)))
        order.append(item)
        left.remove(item[0])
        here = exit_(item)
    improved = True
    while improved and len(order) > 2:
        improved = False
        for i in range(len(order) - 1):
            before = exit_(order[i - 1]) if i > 0 else start
            for j in range(i + 1, len(order)):
                after = entry(order[j + 1]) if j + 1 < len(order) else None
                old = math.dist(before, entry(order[i])) + (math.dist(exit_(order[j]), after) if after else 0.0)
                new = math.dist(before, exit_(order[j])) + (math.dist(entry(order[i]), after) if after else 0.0)
                if new < old - 1e-6:
                    order[i:j + 1] = [reverse(item) for item in reversed(order[i:j + 1])]
                    improved = True
    return order
