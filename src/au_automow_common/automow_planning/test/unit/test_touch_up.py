"""The touch-up pass: passes over what the coverage map shows uncut, inside the mowing domain."""
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point, box

from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.coverage import CoverageGrid
from automow_maps.geometry import grow
from automow_planning.plan import (Cutter, Footprint, PlannerParams, body_conflicts, cuttable_area,
                                   obstacles_from_map, swaths)
from automow_planning.touch_up import TouchUpParams, patch_passes, plan_touch_up, uncut_patches
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
FOOTPRINT = Footprint.from_dimensions(load_dimensions())
PARAMS = PlannerParams(overlap=0.10)
LAWN = [(0.0, 0.0), (8.0, 0.0), (8.0, 5.0), (0.0, 5.0)]


@pytest.fixture(scope="module")
def zones():
    return compute_zones(Perimeter(lawns=[LAWN]), ZoneParams())


def _coverage_with_gaps(zones, gaps):
    """A coverage grid of the cut area, all cut except the boxes in ``gaps``."""
    grid = CoverageGrid(cuttable_area(zones.cut_area, None, CUTTER, FOOTPRINT, PARAMS.body_clearance), CUTTER.radius)
    grid.cut[:] = True
    for x0, y0, x1, y1 in gaps:
        grid.cut &= ~((grid._cx >= x0) & (grid._cx <= x1) & (grid._cy >= y0) & (grid._cy <= y1))
    return grid


def _uncut_left(grid, plan):
    """Share of the grid's uncut cut-area cells the plan's swaths leave uncut."""
    missed = grid.in_cut_area & ~grid.cut
    swept = swaths(plan.disc_path, CUTTER)
    inside = np.array([swept.contains(Point(x, y)) for x, y in zip(grid._cx[missed], grid._cy[missed])])
    return 1.0 - inside.mean()


def test_uncut_patches_are_the_uncut_components_above_the_minimum(zones):
    grid = _coverage_with_gaps(zones, [(2.0, 2.0, 3.0, 2.1), (5.0, 3.0, 5.05, 3.05)])
    patches = uncut_patches(grid.to_map(), min_area=0.02)
    assert len(patches) == 1
    assert patches[0].area == pytest.approx(1.0 * 0.1, abs=0.03)
    assert patches[0].contains(Point(2.5, 2.05))
    assert len(uncut_patches(grid.to_map(), min_area=0.0)) == 2


def test_thin_strips_between_lanes_get_one_pass_each_and_are_swept(zones):
    strips = [(1.0, 1.5, 6.0, 1.6), (2.0, 3.0, 4.0, 3.05), (5.0, 2.4, 6.5, 2.5)]
    grid = _coverage_with_gaps(zones, strips)
    plan, patches = plan_touch_up(zones.safety, zones.cut_area, grid.to_map(), CUTTER, PARAMS, TouchUpParams(),
                                  start=(1.0, 1.0))
    assert len(patches) == 3 and all(len(p.passes) == 1 for p in patches)
    assert plan.n_lanes == 3 and not plan.skipped_cells
    assert _uncut_left(grid, plan) == 0.0
    # each pass runs along its strip (x), not across it
    for patch in patches:
        (ax, ay), (bx, by) = patch.passes[0]
        assert abs(by - ay) < 0.01 and abs(bx - ax) > 1.0
    # the disc centre stays where the main plan lets it go
    assert plan.domain.buffer(1e-6).contains(LineString(plan.disc_path))


def test_a_strip_along_the_cut_area_edge_is_reached_from_inside_the_domain(zones):
    minx, miny, maxx, maxy = zones.cut_area.bounds
    strip = (minx, 1.0, minx + 0.08, 4.0)   # the disc centre cannot go over it: it is moved in
    grid = _coverage_with_gaps(zones, [strip])
    plan, patches = plan_touch_up(zones.safety, zones.cut_area, grid.to_map(), CUTTER, PARAMS, TouchUpParams(),
                                  start=(2.0, 2.0))
    assert plan.n_lanes == 1
    (ax, _), (bx, _) = patches[0].passes[0]
    assert ax > minx + CUTTER.radius - 1e-6 and bx > minx + CUTTER.radius - 1e-6
    assert _uncut_left(grid, plan) == 0.0


def test_a_wide_patch_gets_parallel_passes_a_spacing_apart():
    spacing = CUTTER.diameter - PARAMS.overlap
    patch = box(1.0, 1.0, 4.0, 1.7)
    domain = box(0.0, 0.0, 6.0, 4.0)
    passes, angle = patch_passes(patch, domain, CUTTER, spacing, extend=0.05)
    assert len(passes) == math.ceil(0.7 / spacing)
    ys = sorted(a[1] for a, _ in passes)
    assert np.diff(ys) == pytest.approx(spacing)
    assert np.mean(ys) == pytest.approx(1.35)
    swept = swaths([p for ab in passes for p in ab], CUTTER)  # zigzag order irrelevant for the union
    assert swept.buffer(1e-6).contains(patch)


def test_nothing_uncut_plans_nothing(zones):
    grid = _coverage_with_gaps(zones, [])
    plan, patches = plan_touch_up(zones.safety, zones.cut_area, grid.to_map(), CUTTER, PARAMS, TouchUpParams())
    assert patches == [] and plan.waypoints == [] and plan.n_lanes == 0


def test_touch_up_params_are_range_checked():
    params = TouchUpParams.from_params(lambda name, default: {"~touch_up_passes": 2}.get(name, default))
    assert params.touch_up_passes == 2
    with pytest.raises(ValueError, match="touch_up_min_area"):
        TouchUpParams.from_params(lambda name, default: -1.0 if name == "~touch_up_min_area" else default)


def test_a_wide_patch_is_driven_as_a_zigzag_with_u_turns(zones):
    from automow_planning.mission import select_goals

    grid = _coverage_with_gaps(zones, [(2.0, 2.0, 6.0, 2.55)])   # three passes wide
    plan, patches = plan_touch_up(zones.safety, zones.cut_area, grid.to_map(), CUTTER, PARAMS, TouchUpParams(),
                                  start=(1.0, 1.0))
    assert plan.n_lanes == 3 and _uncut_left(grid, plan) == 0.0
    kinds = [w.kind for w in plan.waypoints]
    assert kinds.count("lane") == 3 and "turn" in kinds
    # one stop to turn onto the first pass and one at the end: the passes are joined without stopping
    stops = [g for g in select_goals(plan.waypoints) if g.stop]
    assert len(stops) <= 3


def test_patches_far_apart_are_visited_in_a_short_order(zones):
    strips = [(1.0, 1.0, 2.0, 1.05), (6.0, 4.0, 7.0, 4.05), (1.0, 4.0, 2.0, 4.05), (6.0, 1.0, 7.0, 1.05)]
    grid = _coverage_with_gaps(zones, strips)
    plan, patches = plan_touch_up(zones.safety, zones.cut_area, grid.to_map(), CUTTER, PARAMS, TouchUpParams(),
                                  start=(0.8, 0.8))
    assert plan.n_lanes == 4
    # round the lawn (15.7 m), not in the strips' listed order back and forth across it (20.5 m)
    assert plan.length < 17.5


class _SplitRouter:
    """A transit router whose domain is two halves either side of x = 5 (a passage it loses)."""

    def route(self, a, b):
        return [tuple(a), tuple(b)] if (a[0] < 5.0) == (b[0] < 5.0) else None

    def costs(self, sources, targets):
        return np.array([[math.dist(s, t) if (s[0] < 5.0) == (t[0] < 5.0) else np.inf for t in targets]
                         for s in sources])


def test_a_transit_the_router_cannot_find_goes_along_a_driven_way():
    from automow_planning.touch_up import _ViaDrivenWays
    way = [(1.0, 1.0), (3.0, 1.0), (4.9, 1.2), (5.1, 1.2), (7.0, 1.0), (9.0, 1.0), (9.0, 3.0)]
    assert _ViaDrivenWays(_SplitRouter(), []).route((2.0, 2.0), (8.0, 2.5)) is None
    for a, b in [((2.0, 2.0), (8.0, 2.5)), ((8.0, 2.5), (2.0, 2.0))]:
        route = _ViaDrivenWays(_SplitRouter(), [way]).route(a, b)
        assert route[0] == a and route[-1] == b
        # straight onto the way's last vertex before the passage, through it, straight off
        expected = [(4.9, 1.2), (5.1, 1.2)]
        assert route[1:-1] == (expected if a[0] < 5.0 else expected[::-1])
    assert _ViaDrivenWays(_SplitRouter(), [way]).route((2.0, 2.0), (3.0, 3.0)) == [(2.0, 2.0), (3.0, 3.0)]


@pytest.fixture(scope="module")
def ring_round_a_tree():
    """A trunk (r 0.12 m) in the middle of the 8 x 5 m lawn, everything cut but the ground within
    0.6 m of it (the ring a plan at clearance 0.15 leaves), and touch-ups over that coverage with
    and without spurs at clearance 0.05."""
    zones = compute_zones(Perimeter(lawns=[LAWN]), ZoneParams())
    grid = OccupancyMap.empty(width=200, height=140, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    gx, gy = np.meshgrid(-1.0 + (np.arange(200) + 0.5) * 0.05, -1.0 + (np.arange(140) + 0.5) * 0.05)
    grid.data[np.hypot(gx - 4.0, gy - 2.5) <= 0.12 + 0.035] = OCCUPIED
    obstacles = obstacles_from_map(grid)
    params = PlannerParams(overlap=0.10, body_clearance=0.15)
    coverage = CoverageGrid(zones.cut_area, CUTTER.radius)
    coverage.cut[:] = ~coverage.cells_in(grow(obstacles, 0.6))
    with_spurs = TouchUpParams(touch_up_spur_min_area=0.02, touch_up_spur_clearance=0.05)
    plans = {spurs: plan_touch_up(zones.safety, zones.cut_area, coverage.to_map(), CUTTER, params, with_spurs,
                                  obstacles, start=(1.0, 1.0), spurs=spurs)[0] for spurs in (False, True)}
    judged = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, 0.05).intersection(grow(obstacles, 0.6))
    return obstacles, judged, plans


def test_spurs_of_the_last_round_reach_into_the_ring_round_a_tree(ring_round_a_tree):
    obstacles, judged, plans = ring_round_a_tree
    without, spurs = plans[False], plans[True]
    assert without.spurs == 0 and not any(w.kind == "reverse" for w in without.waypoints)
    assert spurs.spurs >= 2 and sum(w.kind == "reverse" for w in spurs.waypoints) == spurs.spurs
    cut_without = swaths(without.disc_path, CUTTER).intersection(judged).area / judged.area
    cut_with = swaths(spurs.disc_path, CUTTER).intersection(judged).area / judged.area
    assert cut_with > cut_without + 0.1
    # the spurs keep their own clearance; the passes before them the plan's
    assert body_conflicts(spurs.waypoints, obstacles, FOOTPRINT, 0.05) == []
    first_spur = next(i for i, w in enumerate(spurs.waypoints) if w.kind == "reverse") - 2
    assert body_conflicts(spurs.waypoints[:first_spur + 1], obstacles, FOOTPRINT, 0.15) == []


def test_touch_up_spurs_are_backed_out_of_along_their_own_line(ring_round_a_tree):
    _, _, plans = ring_round_a_tree
    waypoints = plans[True].waypoints
    for i, w in enumerate(waypoints):
        if w.kind == "reverse":
            end, entry = waypoints[i - 1], waypoints[i - 2]
            assert end.kind == "lane" and end.yaw == pytest.approx(w.yaw) and entry.yaw == pytest.approx(w.yaw)
            assert (w.x, w.y) == pytest.approx((entry.x, entry.y))


def test_spurs_go_into_the_last_spur_rounds_only_when_enabled():
    rounds = TouchUpParams(touch_up_passes=3, touch_up_spur_min_area=0.02, touch_up_spur_rounds=2)
    assert [rounds.spurs_in_round(n) for n in (1, 2, 3)] == [False, True, True]
    last_only = TouchUpParams(touch_up_passes=3, touch_up_spur_min_area=0.02)
    assert [last_only.spurs_in_round(n) for n in (1, 2, 3)] == [False, False, True]
    disabled = TouchUpParams(touch_up_passes=3, touch_up_spur_rounds=3)
    assert not any(disabled.spurs_in_round(n) for n in (1, 2, 3))


def test_touch_up_spur_params_are_range_checked():
    get = {"~touch_up_spur_clearance": -0.1}.get
    with pytest.raises(ValueError, match="touch_up_spur_clearance"):
        TouchUpParams.from_params(lambda name, default: get(name, default))
