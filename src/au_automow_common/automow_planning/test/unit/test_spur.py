"""Spurs (spur.py): lanes driven straight into ground where the robot cannot turn in place and
backed out along the same line - beside a tree by the lawn's end, into a narrow dead end."""
import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Polygon, box

from automow_maps.geometry import contains_points, grow, shrink
from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.mission import select_goals
from automow_planning.plan import (Cutter, Footprint, PlannerParams, Waypoint, body_conflicts, cuttable_area,
                                   obstacles_from_map, plan_mow, swaths)
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
FOOTPRINT = Footprint.from_dimensions(load_dimensions())
# planning.yaml's overlap and body clearance (the full stack's)
PARAMS = PlannerParams(overlap=0.10, body_clearance=0.15)


def _trees(*trees):
    grid = OccupancyMap.empty(width=160, height=120, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    gx, gy = np.meshgrid(-1.0 + (np.arange(160) + 0.5) * 0.05, -1.0 + (np.arange(120) + 0.5) * 0.05)
    for cx, cy, r in trees:
        grid.data[np.hypot(gx - cx, gy - cy) <= r + 0.035] = OCCUPIED
    return obstacles_from_map(grid)


def _plan(lawn, obstacles, params=PARAMS):
    zones = compute_zones(Perimeter(lawns=[lawn]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, params, obstacles=obstacles, start=(1.6, 1.6))
    return zones, plan


def _reach(zones, obstacles, plan, params=PARAMS):
    cuttable = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, params.body_clearance)
    return swaths(plan.disc_path, CUTTER).intersection(cuttable).area / cuttable.area


# small_lawn as the rostest records it: the operator's track 1 m inside the 6 x 4 m lawn, the
# tree 0.5 m inside the track's east end
SMALL_LAWN = [(1.0, 1.0), (5.0, 1.0), (5.0, 3.0), (1.0, 3.0)]


@pytest.fixture(scope="module")
def tree_by_the_end():
    obstacles = _trees((4.5, 2.0, 0.12))
    zones, plan = _plan(SMALL_LAWN, obstacles)
    _, without = _plan(SMALL_LAWN, obstacles, dataclasses.replace(PARAMS, spur_min_area=0.0))
    return zones, obstacles, plan, without


def test_spurs_reach_the_lawns_end_past_which_the_robot_cannot_turn(tree_by_the_end):
    zones, obstacles, plan, without = tree_by_the_end
    assert plan.spurs >= 2 and without.spurs == 0
    assert not any(w.kind == "reverse" for w in without.waypoints)
    before, after = _reach(zones, obstacles, without), _reach(zones, obstacles, plan)
    assert before < 0.85 and after > 0.95
    # north and south of the tree, up to the cut area's end
    ends = [plan.disc_path[i - 1] for i, w in enumerate(plan.waypoints) if w.kind == "reverse"]
    assert any(p[0] > 4.5 and p[1] > 2.3 for p in ends) and any(p[0] > 4.5 and p[1] < 1.7 for p in ends)


def test_a_spur_is_backed_out_of_along_its_own_line_facing_the_same_way(tree_by_the_end):
    zones, obstacles, plan, _ = tree_by_the_end
    for i, w in enumerate(plan.waypoints):
        if w.kind != "reverse":
            continue
        end, entry = plan.waypoints[i - 1], plan.waypoints[i - 2]
        assert end.kind == "lane" and end.yaw == pytest.approx(w.yaw) and entry.yaw == pytest.approx(w.yaw)
        assert (w.x, w.y) == pytest.approx((entry.x, entry.y))
        # the end lies ahead of the way out's goal, on its line: it is straight behind the robot
        along = (end.x - w.x) * math.cos(w.yaw) + (end.y - w.y) * math.sin(w.yaw)
        beside = -(end.x - w.x) * math.sin(w.yaw) + (end.y - w.y) * math.cos(w.yaw)
        assert along > 0.1 and abs(beside) < 1e-9


def test_spurs_keep_the_body_clear_and_the_disc_inside_the_cut_area(tree_by_the_end):
    zones, obstacles, plan, _ = tree_by_the_end
    assert body_conflicts(plan.waypoints, obstacles, FOOTPRINT, PARAMS.body_clearance) == []
    assert LineString([(w.x, w.y) for w in plan.waypoints]).within(zones.safety)
    inside = shrink(zones.cut_area, CUTTER.radius)
    for i, w in enumerate(plan.waypoints):
        if w.kind == "reverse":
            assert LineString([plan.disc_path[i - 1], plan.disc_path[i]]).within(inside)


def test_the_spurs_ends_and_ways_out_are_stop_goals(tree_by_the_end):
    _, _, plan, _ = tree_by_the_end
    goals = select_goals(plan.waypoints)
    stops = {id(g.waypoint) for g in goals if g.stop}
    for i, w in enumerate(plan.waypoints):
        if w.kind == "reverse":
            assert id(w) in stops and id(plan.waypoints[i - 1]) in stops


def test_a_narrow_dead_end_is_mown_by_spurs():
    # an arm 1.1 m wide and 1.5 m long off a 4 x 3 m lawn, hedged 5 cm outside its edge: too
    # narrow to turn in (the turning circle plus the clearance is 1.28 m across)
    lawn = Polygon([(1.0, 1.0), (5.0, 1.0), (5.0, 4.0), (3.1, 4.0), (3.1, 5.5), (2.0, 5.5), (2.0, 4.0), (1.0, 4.0)])
    grid = OccupancyMap.empty(width=160, height=160, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    gx, gy = np.meshgrid(-1.0 + (np.arange(160) + 0.5) * 0.05, -1.0 + (np.arange(160) + 0.5) * 0.05)
    grid.data[~contains_points(grow(lawn, 0.05), gx, gy)] = OCCUPIED
    obstacles = obstacles_from_map(grid)
    ring = list(lawn.exterior.coords)[:-1]
    zones, plan = _plan(ring, obstacles)
    _, without = _plan(ring, obstacles, dataclasses.replace(PARAMS, spur_min_area=0.0))
    arm = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, PARAMS.body_clearance).intersection(
        box(1.9, 4.3, 3.2, 6.0))
    cut_before = swaths(without.disc_path, CUTTER).intersection(arm).area / arm.area
    cut_after = swaths(plan.disc_path, CUTTER).intersection(arm).area / arm.area
    assert plan.spurs >= 1 and cut_before < 0.5 and cut_after > 0.9, (cut_before, cut_after)
    assert body_conflicts(plan.waypoints, obstacles, FOOTPRINT, PARAMS.body_clearance) == []


def test_body_conflicts_checks_the_body_backing_up():
    obstacles = _trees((2.0, 2.0, 0.1))
    # facing +x, backed from x = 3.2 to 2.6: the rear (0.21 m behind base_link) comes to 2.39,
    # 0.25 m from the trunk's edge at about 2.14 (facing the way it goes, the bumper would have
    # come to 2.17)
    way = [Waypoint(2.6, 2.0, 0.0, "transit"), Waypoint(3.2, 2.0, 0.0, "lane"), Waypoint(2.6, 2.0, 0.0, "reverse")]
    assert body_conflicts(way, obstacles, FOOTPRINT, 0.05) == []
    near = [Waypoint(2.45, 2.0, 0.0, "transit"), Waypoint(3.2, 2.0, 0.0, "lane"),
            Waypoint(2.45, 2.0, 0.0, "reverse")]
    conflicts = body_conflicts(near, obstacles, FOOTPRINT, 0.2)
    assert conflicts and all(kind == "sweep" for _, kind, _ in conflicts)
    # a spur's end is no turn in place: the robot faces the same way both ways
    assert not any(kind == "turn" for _, kind, _ in body_conflicts(way, obstacles, FOOTPRINT, 0.3))
