"""The lane planner: never across a no-go area or a map obstacle, and the swaths cover what the
blade can reach."""
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon

from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.plan import (Cutter, PlanError, PlannerParams, TransitRouter, choose_angle, decompose,
                                   lanes, obstacles_from_map, plan_mow, reachable_area, swaths)
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
LAWN = [(0.0, 0.0), (12.0, 0.0), (12.0, 4.0), (9.0, 6.0), (12.0, 9.0), (0.0, 9.0)]
FLOWER_BED = [(3.0, 3.0), (5.0, 3.0), (5.0, 5.0), (3.0, 5.0)]


def _map_with_tree(cx=8.0, cy=2.2, half=0.25):
    grid = OccupancyMap.empty(width=300, height=240, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    c0, r0 = grid.world_to_cell(cx - half, cy - half)
    c1, r1 = grid.world_to_cell(cx + half, cy + half)
    grid.data[r0:r1, c0:c1] = OCCUPIED
    return grid


@pytest.fixture(scope="module")
def scene():
    zones = compute_zones(Perimeter(lawns=[LAWN[::-1]], no_go=[FLOWER_BED]), ZoneParams())
    obstacles = obstacles_from_map(_map_with_tree())
    params = PlannerParams()
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, params, obstacles=obstacles, start=(1.0, 1.0))
    return zones, obstacles, params, plan


def test_obstacles_from_map_are_the_occupied_cells():
    grid = _map_with_tree(cx=2.0, cy=3.0, half=0.25)
    obstacles = obstacles_from_map(grid)
    assert obstacles.area == pytest.approx(0.5 * 0.5, rel=1e-6)
    assert obstacles.contains(Point(2.0, 3.0)) and not obstacles.contains(Point(2.4, 3.0))


def test_path_stays_clear_of_no_go_and_obstacles(scene):
    zones, obstacles, params, plan = scene
    bed = Polygon(FLOWER_BED)
    base_path = LineString([(w.x, w.y) for w in plan.waypoints])
    disc_path = LineString(plan.disc_path)
    # The robot's reference point keeps the safety offset from the bed and the clearance from
    # the tree; the disc centre keeps at least a disc radius plus the cut offset from both.
    assert base_path.distance(bed) >= ZoneParams().safety_offset - 1e-6
    assert base_path.distance(obstacles) >= params.obstacle_clearance - 1e-6
    assert disc_path.distance(bed) >= CUTTER.radius + ZoneParams().cut_offset - 1e-6
    assert disc_path.within(plan.domain.buffer(1e-6))
    for w in plan.waypoints:
        assert zones.safety.buffer(1e-6).contains(Point(w.x, w.y))


def test_every_lane_lies_inside_the_domain(scene):
    _, _, _, plan = scene
    pts = plan.disc_path
    kinds = [w.kind for w in plan.waypoints]
    lane_segments = [LineString([pts[i - 1], pts[i]]) for i in range(1, len(pts)) if kinds[i] == "lane"]
    assert len(lane_segments) == plan.n_lanes
    assert plan.n_cells >= 3  # the bed and the tree split the lawn
    for seg in lane_segments:
        assert seg.within(plan.domain.buffer(1e-6))


def test_swaths_cover_the_reachable_cut_area(scene):
    zones, _, _, plan = scene
    reachable = reachable_area(plan.domain, CUTTER)
    assert reachable.within(zones.cut_area.buffer(1e-6))
    missed = reachable.difference(swaths(plan.disc_path, CUTTER))
    # What is left is a sliver along the outline about simplify_tolerance wide (the lap is
    # thinned to that tolerance inside the domain; a little more in the 45 degree corner),
    # nowhere a real gap.
    tolerance = PlannerParams().simplify_tolerance
    assert missed.area < tolerance * reachable.boundary.length
    assert missed.buffer(-tolerance).is_empty


def test_lane_spacing_and_first_lane_half_a_width_inside():
    square = Polygon([(0, 0), (6, 0), (6, 3), (0, 3)])
    spacing = 0.25
    lines = lanes(square, 0.0, spacing)
    offsets = [v for v, _ in lines]
    assert offsets[0] == pytest.approx(spacing / 2)
    assert np.allclose(np.diff(offsets), spacing)
    assert 3.0 - offsets[-1] <= spacing
    assert all(segs == [(pytest.approx(0.0), pytest.approx(6.0))] for _, segs in lines)


def test_angle_follows_the_long_side_of_a_rotated_strip():
    strip = Polygon([(0, 0), (20, 0), (20, 2), (0, 2)])
    rotated = Polygon([(math.cos(0.5) * x - math.sin(0.5) * y, math.sin(0.5) * x + math.cos(0.5) * y)
                       for x, y in strip.exterior.coords])
    angle = choose_angle(rotated, 0.25, 5.0, 2.0)
    assert math.isclose(angle % math.pi, 0.5, abs_tol=1e-6)


def test_decompose_splits_around_an_island():
    area = Polygon([(0, 0), (10, 0), (10, 6), (0, 6)], [[(4, 2), (6, 2), (6, 4), (4, 4)]])
    cells = decompose(lanes(area, 0.0, 0.5))
    assert len(cells) == 4  # below, left, right, above the island
    for cell in cells:
        for (v0, _, _), (v1, _, _) in zip(cell, cell[1:]):
            assert v1 - v0 == pytest.approx(0.5)


def test_router_goes_around_a_wall():
    area = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(4, 1), (6, 1), (6, 9.5), (4, 9.5)]])  # a wall
    router = TransitRouter(area, 0.1)
    route = router.route((2, 5), (8, 5))
    line = LineString(route)
    assert line.within(area.buffer(1e-6))
    assert line.length < 2 * (4.5 + 2.2)


def test_overlap_too_large_is_rejected():
    zones = compute_zones(Perimeter(lawns=[LAWN]), ZoneParams())
    with pytest.raises(PlanError, match="~overlap"):
        plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(overlap=CUTTER.diameter))


def test_params_named_in_errors():
    with pytest.raises(ValueError, match="~perimeter_laps"):
        PlannerParams.from_params(lambda n, d: -1 if n == "~perimeter_laps" else d)


def test_each_lane_is_driven_with_the_disc_on_its_line(scene):
    _, _, _, plan = scene
    wps = plan.waypoints
    for i in range(1, len(wps)):
        if wps[i].kind != "lane":
            continue
        a, b = plan.disc_path[i - 1], plan.disc_path[i]
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        for wp, disc in ((wps[i - 1], a), (wps[i], b)):
            assert math.isclose(math.cos(wp.yaw - heading), 1.0, abs_tol=1e-9)
            x = wp.x + math.cos(wp.yaw) * CUTTER.x - math.sin(wp.yaw) * CUTTER.y
            y = wp.y + math.sin(wp.yaw) * CUTTER.x + math.cos(wp.yaw) * CUTTER.y
            assert (x, y) == pytest.approx(disc, abs=1e-9)
