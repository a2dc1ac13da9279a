"""Ring spurs (ring.py): arcs round a small trunk, driven in along a tangent from the mowing
domain and backed out along the arc's end tangent - by a tree near the lawn's end, where the
plan's island rings find no tangent way in and out."""
import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import Point

from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.coverage import CoverageGrid
from automow_planning.mission import select_goals
from automow_planning.plan import (CORNER_SPLIT, Cutter, Footprint, PlannerParams, body_conflicts, cuttable_area,
                                   obstacles_from_map, plan_mow, swaths)
from automow_planning.ring import small_islands
from automow_planning.touch_up import TouchUpParams, plan_touch_up
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
FOOTPRINT = Footprint.from_dimensions(load_dimensions())
PARAMS = PlannerParams(overlap=0.10, body_clearance=0.15)   # planning.yaml's
SPURS = TouchUpParams(touch_up_spur_min_area=0.02, touch_up_spur_clearance=0.10)
RINGS = dataclasses.replace(SPURS, touch_up_ring_clearance=0.08)
# small_lawn as the rostest records it: the operator's track 1 m inside the 6 x 4 m lawn, the
# tree (r 0.12 m) 0.5 m inside the track's east end, 0.2 m inside the safety zone's edge
SMALL_LAWN = [(1.0, 1.0), (5.0, 1.0), (5.0, 3.0), (1.0, 3.0)]
TREE = (4.5, 2.0, 0.12)


def _trees(*trees):
    grid = OccupancyMap.empty(width=160, height=120, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    gx, gy = np.meshgrid(-1.0 + (np.arange(160) + 0.5) * 0.05, -1.0 + (np.arange(120) + 0.5) * 0.05)
    for cx, cy, r in trees:
        grid.data[np.hypot(gx - cx, gy - cy) <= r] = OCCUPIED
    return obstacles_from_map(grid)


@pytest.fixture(scope="module")
def tree_by_the_end():
    """The plan, its swaths as the coverage map, and the spur round's touch-up over that with and
    without ring spurs."""
    obstacles = _trees(TREE)
    zones = compute_zones(Perimeter(lawns=[SMALL_LAWN]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PARAMS, obstacles, start=(1.6, 1.6))
    coverage = CoverageGrid(zones.cut_area, CUTTER.radius)
    for a, b in zip(plan.disc_path[:-1], plan.disc_path[1:]):
        coverage.mark_segment(a, b)
    touch_ups = {name: plan_touch_up(zones.safety, zones.cut_area, coverage.to_map(), CUTTER, PARAMS, tp, obstacles,
                                     plan.disc_path[-1], ways=[plan.disc_path], spurs=True)[0]
                 for name, tp in (("spurs", SPURS), ("rings", RINGS))}
    return zones, obstacles, plan, touch_ups


def _ring_spurs(waypoints):
    """(lead's start, arc waypoints, backed-out waypoint) for each ring spur."""
    out = []
    for i, w in enumerate(waypoints):
        if w.kind == "reverse" and waypoints[i - 1].kind == "ring":
            k = i - 1
            while waypoints[k].kind == "ring":
                k -= 1
            out.append((waypoints[k - 1], waypoints[k:i], w))
    return out


def test_the_tree_by_the_end_is_a_small_island_and_its_plan_rings_do_not_fit(tree_by_the_end):
    zones, obstacles, plan, _ = tree_by_the_end
    assert len(small_islands(obstacles, zones.safety, FOOTPRINT.half_width + 0.08)) == 1
    assert plan.islands == 0 and plan.islands_skipped == 1


def test_ring_spurs_cut_the_ring_round_the_tree_that_straight_spurs_leave(tree_by_the_end):
    zones, obstacles, plan, touch_ups = tree_by_the_end
    spurs, rings = touch_ups["spurs"], touch_ups["rings"]
    assert spurs.ring_spurs == 0 and rings.ring_spurs >= 2
    assert len(_ring_spurs(rings.waypoints)) == rings.ring_spurs
    # judged as the demo judges: the cuttable area at the code's clearance 0.05
    judged = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, 0.05)
    planned = swaths(plan.disc_path, CUTTER)

    def share(touch_up):
        return planned.union(swaths(touch_up.disc_path, CUTTER)).intersection(judged).area / judged.area

    assert share(rings) > share(spurs) + 0.02
    near = judged.intersection(Point(TREE[:2]).buffer(0.6))
    missed = near.difference(planned.union(swaths(rings.disc_path, CUTTER)))
    assert missed.area < 0.4 * near.difference(planned.union(swaths(spurs.disc_path, CUTTER))).area


def test_ring_spurs_keep_their_clearance_in_the_safety_zone_and_never_turn_by_the_tree(tree_by_the_end):
    zones, obstacles, _, touch_ups = tree_by_the_end
    waypoints = touch_ups["rings"].waypoints
    # the sweep along every segment (backwards into a reverse waypoint) and every turn in place
    assert body_conflicts(waypoints, obstacles, FOOTPRINT, RINGS.touch_up_ring_clearance) == []
    for start, arc, out in _ring_spurs(waypoints):
        for w in [start] + arc + [out]:
            assert zones.safety.contains(Point(w.x, w.y))
        # the robot turns in place only where the disc is in the mowing domain
        for w in (start, out):
            disc = (w.x + CUTTER.x * math.cos(w.yaw), w.y + CUTTER.x * math.sin(w.yaw))
            assert touch_ups["rings"].domain.buffer(1e-3).contains(Point(disc))
        # in straight along the arc's first heading, smoothly along the arc
        assert math.atan2(arc[0].y - start.y, arc[0].x - start.x) == pytest.approx(arc[0].yaw, abs=1e-3)
        assert start.yaw == pytest.approx(arc[0].yaw, abs=1e-6)
        for a, b in zip(arc[:-1], arc[1:]):
            assert abs(math.remainder(b.yaw - a.yaw, 2 * math.pi)) < 0.5 * CORNER_SPLIT


def test_a_ring_spur_is_backed_out_straight_behind_its_arcs_end(tree_by_the_end):
    _, _, _, touch_ups = tree_by_the_end
    for _, arc, out in _ring_spurs(touch_ups["rings"].waypoints):
        end = arc[-1]
        assert out.yaw == pytest.approx(end.yaw)
        c, s = math.cos(end.yaw), math.sin(end.yaw)
        dx, dy = out.x - end.x, out.y - end.y
        assert -s * dx + c * dy == pytest.approx(0.0, abs=1e-3)   # on the line behind
        assert c * dx + s * dy < -0.3                             # backwards, out of the tree's reach
        assert math.hypot(dx, dy) <= 3.0                          # move_base's straight reverse leg


def test_ring_goals_are_denser_and_the_arcs_end_is_a_stop(tree_by_the_end):
    _, _, _, touch_ups = tree_by_the_end
    waypoints = touch_ups["rings"].waypoints
    sparse = select_goals(waypoints, 0.4)
    dense = select_goals(waypoints, 0.4, ring_spacing=0.15)
    assert sum(g.waypoint.kind == "ring" for g in dense) > sum(g.waypoint.kind == "ring" for g in sparse)
    rings = [g for g in dense if g.waypoint.kind == "ring"]
    for a, b in zip(rings[:-1], rings[1:]):
        if not a.stop:
            assert math.hypot(b.waypoint.x - a.waypoint.x, b.waypoint.y - a.waypoint.y) < 0.15 + 0.05
    for i, g in enumerate(dense):
        if g.waypoint.kind == "reverse":
            assert g.stop and dense[i - 1].stop and dense[i - 1].waypoint.kind == "ring"


def test_no_ring_spurs_without_a_ring_clearance(tree_by_the_end):
    _, _, _, touch_ups = tree_by_the_end
    assert not any(w.kind == "ring" for w in touch_ups["spurs"].waypoints)


def test_the_ring_clearance_is_range_checked():
    get = {"~touch_up_ring_clearance": -0.1}.get
    with pytest.raises(ValueError, match="touch_up_ring_clearance"):
        TouchUpParams.from_params(lambda name, default: get(name, default))
