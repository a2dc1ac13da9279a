"""The lane planner: never across a no-go area or a map obstacle, and the swaths cover what the
blade can reach."""
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon

from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_maps.geometry import grow, shrink
from automow_planning.plan import (CORNER_SPLIT, Cutter, _BaseCheck, Footprint, PlanError, PlannerParams, TransitRouter,
                                   _nearest_ring_start, body_conflicts, choose_angle, cuttable_area, decompose, lanes,
                                   _to_waypoints, obstacles_from_map, order_cells, plan_mow, plan_shortfall,
                                   swaths)
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
FOOTPRINT = Footprint.from_dimensions(load_dimensions())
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


def test_small_isolated_obstacles_grow_to_the_minimum_size_and_large_ones_stay():
    grid = _map_with_tree(cx=2.0, cy=3.0, half=0.025)           # one cell: a trunk seen from afar
    col, row = grid.world_to_cell(6.0, 3.0)
    grid.data[row - 10:row + 10, col - 10:col + 10] = OCCUPIED   # 1 m across: a shed, say
    plain = obstacles_from_map(grid)
    grown = obstacles_from_map(grid, min_size=0.4)
    assert not plain.contains(Point(2.15, 3.0))
    assert grown.contains(Point(2.15, 3.0)) and grown.contains(Point(1.85, 3.0))
    assert not grown.contains(Point(2.25, 3.0))
    assert grown.intersection(Polygon([(5, 2), (7, 2), (7, 4), (5, 4)])).area == pytest.approx(1.0, rel=1e-6)
    assert obstacles_from_map(grid, min_size=0.0).equals(plain)


def _trunk_outline(grid, cx, cy, radius, bearings):
    """Marks the cells of a trunk's outline at the given bearings [deg] (what the scanner saw)."""
    for bearing in bearings:
        a = math.radians(bearing)
        col, row = grid.world_to_cell(cx + radius * math.cos(a), cy + radius * math.sin(a))
        grid.data[row, col] = OCCUPIED


def test_a_trunk_mapped_all_round_stays_as_mapped_and_its_near_side_alone_grows():
    all_round = OccupancyMap.empty(width=100, height=100, resolution=0.05, origin=(0.0, 0.0, 0.0), value=FREE)
    _trunk_outline(all_round, 2.5, 2.5, 0.12, range(0, 360, 15))
    assert obstacles_from_map(all_round, min_size=0.4).equals(obstacles_from_map(all_round))
    near_side = OccupancyMap.empty(width=100, height=100, resolution=0.05, origin=(0.0, 0.0, 0.0), value=FREE)
    _trunk_outline(near_side, 2.5, 2.5, 0.12, range(180, 361, 15))   # seen from the south only
    grown = obstacles_from_map(near_side, min_size=0.4)
    assert grown.area > obstacles_from_map(near_side).area + 0.05
    assert grown.contains(Point(2.5, 2.62))                         # the unseen back is kept off


def test_scattered_cells_of_one_obstacle_stay_as_mapped():
    grid = _map_with_tree(cx=2.0, cy=3.0, half=0.025)
    for dx, dy in ((0.2, 0.0), (0.1, 0.2), (-0.1, 0.25)):          # a shrub's cells, 0.2 m apart
        col, row = grid.world_to_cell(2.0 + dx, 3.0 + dy)
        grid.data[row, col] = OCCUPIED
    assert obstacles_from_map(grid, min_size=0.4).equals(obstacles_from_map(grid))


def test_path_stays_clear_of_no_go_and_obstacles(scene):
    zones, obstacles, params, plan = scene
    bed = Polygon(FLOWER_BED)
    base_path = LineString([(w.x, w.y) for w in plan.waypoints])
    disc_path = LineString(plan.disc_path)
    # The robot's reference point keeps the safety offset from the bed; the disc centre at
    # least a disc radius plus the cut offset.
    assert base_path.distance(bed) >= ZoneParams().safety_offset - 1e-6
    assert disc_path.distance(bed) >= CUTTER.radius + ZoneParams().cut_offset - 1e-6
    for w in plan.waypoints:
        assert zones.safety.buffer(1e-6).contains(Point(w.x, w.y))
    # The body: its outline swept along every segment keeps the clearance from the tree, and
    # wherever the robot turns in place the whole turning circle does.
    assert body_conflicts(plan.waypoints, obstacles, FOOTPRINT, params.body_clearance) == []


def test_the_body_check_sees_a_turn_next_to_a_tree():
    from automow_planning.plan import Waypoint
    tree = Point(1.0, 0.6).buffer(0.1)
    passing = [Waypoint(0.0, 0.0, 0.0, "lane"), Waypoint(2.0, 0.0, 0.0, "lane")]   # side 0.27 off
    assert body_conflicts(passing, tree, FOOTPRINT, 0.05) == []
    turning = passing[:1] + [Waypoint(1.0, 0.0, 0.0, "lane"), Waypoint(1.0, -1.0, 0.0, "turn")]
    assert [kind for _, kind, _ in body_conflicts(turning, tree, FOOTPRINT, 0.05)] == ["turn"]


def test_islands_get_laps_hugging_them(scene):
    """Around the tree the disc comes as close as the body lets it: the body's side overhang
    beyond the disc plus the clearance, about, from the tree's outline."""
    _, obstacles, params, plan = scene
    assert plan.islands >= 2 and plan.islands_skipped == 0
    nearest = min(obstacles.distance(Point(p)) for p in plan.disc_path)
    hug = FOOTPRINT.half_width + params.body_clearance
    assert hug - 0.01 <= nearest <= hug + 0.03
    assert FOOTPRINT.overhang(CUTTER) == pytest.approx(0.08)   # 0.23 m half width - 0.15 m disc radius


def test_every_lane_lies_inside_the_domain(scene):
    _, _, _, plan = scene
    pts = plan.disc_path
    kinds = [w.kind for w in plan.waypoints]
    lane_segments = [LineString([pts[i - 1], pts[i]]) for i in range(1, len(pts)) if kinds[i] == "lane"]
    assert len(lane_segments) == plan.n_lanes
    assert plan.n_cells >= 3  # the bed and the tree split the lawn
    for seg in lane_segments:
        assert seg.within(plan.domain.buffer(1e-6))


def test_swaths_cover_the_cuttable_area(scene):
    """Everything the blade can physically reach is cut: the cut area minus a ring of the body's
    overhang plus clearance around the map's obstacles (and minus the corners a round disc
    inside the cut area cannot reach)."""
    zones, obstacles, params, plan = scene
    cuttable = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, params.body_clearance)
    assert cuttable.area < zones.cut_area.area
    target = cuttable.intersection(grow(shrink(zones.cut_area, CUTTER.radius), CUTTER.radius))
    missed = target.difference(swaths(plan.disc_path, CUTTER))
    # What is left: slivers along the outline of about the tracking margin plus the thinning
    # tolerance, a few millimetres where the disc swings out on a hugging lap's bends, and
    # between a lap and the nearest lane end or lane at an oblique edge up to 7 cm; no real gap.
    assert missed.area < 0.01 * target.area
    assert missed.buffer(-0.035).is_empty


def test_u_turns_join_the_lanes_without_stopping():
    """Between two lanes of a cell base_link drives straight on and a half circle: it never
    turns by more than the corner threshold at a waypoint, so it never stops there to turn in
    place, and it faces along its way (a path a differential drive can follow)."""
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 5), (0, 5)]]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0))
    wps = plan.waypoints
    kinds = [w.kind for w in wps]
    u_turns = 0
    for i in range(1, len(wps) - 1):
        if kinds[i] == "lane" and kinds[i + 1] == "turn":
            j = i + 1
            while kinds[j] == "turn":
                j += 1
            assert kinds[j] == "lane" and j - i > 3
            u_turns += 1
            for k in range(i, j + 1):
                a, b = wps[k - 1], wps[k]
                heading = math.atan2(b.y - a.y, b.x - a.x)
                for yaw in (a.yaw, b.yaw):
                    assert abs(math.atan2(math.sin(heading - yaw), math.cos(heading - yaw))) <= CORNER_SPLIT / 2
    assert plan.n_cells == 1 and u_turns == plan.n_lanes - 1
    assert LineString([(w.x, w.y) for w in wps]).within(zones.safety)


def test_lane_spacing_and_first_lane_half_a_width_inside():
    square = Polygon([(0, 0), (6, 0), (6, 3), (0, 3)])
    spacing = 0.25
    lines = lanes(square, 0.0, spacing)
    offsets = [v for v, _ in lines]
    assert offsets[0] == pytest.approx(spacing / 2)
    assert np.allclose(np.diff(offsets), spacing)
    assert 3.0 - offsets[-1] == pytest.approx(spacing / 2)
    assert all(segs == [(pytest.approx(0.0), pytest.approx(6.0))] for _, segs in lines)


def test_lanes_spread_evenly_when_the_width_is_no_multiple_of_the_spacing():
    strip = Polygon([(0, 0), (6, 0), (6, 3.1), (0, 3.1)])
    offsets = [v for v, _ in lanes(strip, 0.0, 0.25)]
    step = np.diff(offsets)
    assert np.allclose(step, step[0]) and step[0] <= 0.25
    assert offsets[0] == pytest.approx(step[0] / 2) and 3.1 - offsets[-1] == pytest.approx(step[0] / 2)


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


def test_decompose_ends_a_cell_where_the_lanes_get_much_shorter_at_an_inner_corner():
    """An L: the lines below the corner span the whole width, those above only the arm; the
    zigzag would drive the long lane's overhang back to the arm, so the arm is a cell of its own."""
    area = Polygon([(0, 0), (10, 0), (10, 3), (4, 3), (4, 8), (0, 8)])
    cells = decompose(lanes(area, 0.0, 0.5))
    assert len(cells) == 2
    assert all(t1 - t0 > 9.0 for _, t0, t1 in cells[0]) and all(t1 - t0 < 4.5 for _, t0, t1 in cells[1])


def test_decompose_keeps_an_oblique_edge_steady_steps_in_one_cell():
    """A parallelogram at a shallow angle: every lane's ends step by more than the jump, evenly;
    at most the first line is a cell of its own (nothing before it to tell a slope)."""
    area = Polygon([(0, 0), (10, 0), (25, 3), (15, 3)])   # the ends step 1.25 m a line
    cells = decompose(lanes(area, 0.0, 0.25))
    assert len(cells) <= 2 and max(len(c) for c in cells) >= 11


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


def test_a_lap_starts_and_ends_on_a_straight_edge_not_at_a_corner():
    """Started at a corner, the robot would arrive there facing one edge and leave along the
    other: base_link's first stretch would run askew and the disc miss the edge's outer row."""
    ring = [(0.0, 0.0), (10.0, 0.0), (10.0, 5.0), (0.0, 5.0), (0.0, 0.0)]
    tour = _nearest_ring_start(ring, (-1.0, -1.0))
    assert tour[0] == tour[-1] == pytest.approx((0.2, 0.0))
    assert tour[1:-1] == [(10.0, 0.0), (10.0, 5.0), (0.0, 5.0), (0.0, 0.0)]
    assert _nearest_ring_start(ring, (4.0, 6.0))[0] == pytest.approx((4.0, 5.0))
    # a ring of short chords only (a circle's buffer) starts at its nearest vertex
    circle = list(Point(0.0, 0.0).buffer(1.0, 16).exterior.coords)
    start = _nearest_ring_start(circle, (2.0, 0.0))
    assert start[0] == start[-1] == pytest.approx((1.0, 0.0))


def test_the_lap_reaches_into_convex_corners_with_the_disc():
    """At a convex corner of the lawn the disc goes right into the corner along one edge and
    leaves it along the other (base_link hops between the two in place): no corner left uncut."""
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 5), (0, 5)]]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0))
    corners = [(x, y) for x, y in plan.domain.exterior.coords[:-1]]
    assert len(corners) == 4
    discs = [(w.x + CUTTER.x * math.cos(w.yaw), w.y + CUTTER.x * math.sin(w.yaw), w.yaw) for w in plan.waypoints]
    for cx, cy in corners:
        yaws = {round(math.degrees(yaw)) % 360 for x, y, yaw in discs if math.hypot(x - cx, y - cy) < 0.005}
        assert len(yaws) >= 2, (cx, cy, yaws)     # arriving along one edge, leaving along the other
    for w in plan.waypoints:
        assert zones.safety.buffer(1e-6).contains(Point(w.x, w.y))


def test_cuttable_area_leaves_out_what_no_disc_inside_reaches():
    """A round disc wholly inside a square cut area misses its four corners, r^2 (1 - pi/4)
    each; nothing else is left out where there are no obstacles."""
    cut = Polygon([(0, 0), (4, 0), (4, 3), (0, 3)])
    cuttable = cuttable_area(cut, None, CUTTER, FOOTPRINT, 0.05)
    corner = CUTTER.radius ** 2 * (1 - math.pi / 4)
    assert cuttable.area == pytest.approx(cut.area - 4 * corner, rel=1e-3)
    assert not cuttable.contains(Point(0.01, 0.01)) and cuttable.contains(Point(2.0, 0.01))


def test_the_lap_runs_parallel_to_a_long_edge_up_to_an_arc():
    """Where a long straight edge of the lap meets the arc of a concave corner, base_link faces
    along the edge at its end (not between edge and arc): its path along the edge is not askew."""
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 3), (4, 3), (4, 6), (0, 6)]]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0))
    laps = [w for w in plan.waypoints if w.kind == "lap"]
    edge_y = 3.0 - ZoneParams().cut_offset - CUTTER.radius - PlannerParams().tracking_margin - 0.001 - 0.0005
    on_edge = [w for w in laps if abs(w.y - edge_y) < 0.01 and 4.05 < w.x < 8.0]
    assert on_edge
    assert all(abs(math.sin(w.yaw)) < 1e-3 and w.y == pytest.approx(edge_y, abs=5e-4) for w in on_edge)


def test_a_cell_starting_on_the_neighbouring_line_is_joined_by_a_u_turn():
    """Below a flower bed the lanes form one cell, beside it two more: where the next cell
    starts on the line next to the last lane's end, heading back, the robot U-turns into it
    without stopping (no transit with two turns in place)."""
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (10, 0), (10, 6), (0, 6)]], no_go=[[(4, 3), (6, 3), (6, 5), (4, 5)]]),
                          ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0))
    assert plan.n_cells >= 3
    wps = plan.waypoints

    def heading(a, b):
        return math.atan2(b.y - a.y, b.x - a.x)

    smooth_joins = 0
    i = 0
    while i < len(wps) - 1:
        if wps[i].kind == "lane" and wps[i + 1].kind == "turn":
            j = i + 1
            while j < len(wps) and wps[j].kind == "turn":
                j += 1
            if j < len(wps) and wps[j].kind == "lane":
                turns = [abs(math.atan2(math.sin(heading(wps[k], wps[k + 1]) - heading(wps[k - 1], wps[k])),
                                        math.cos(heading(wps[k], wps[k + 1]) - heading(wps[k - 1], wps[k]))))
                         for k in range(i, j) if (wps[k].x, wps[k].y) != (wps[k + 1].x, wps[k + 1].y)]
                smooth_joins += all(t <= CORNER_SPLIT for t in turns)
            i = j
        else:
            i += 1
    # more smooth joins than there are lane pairs inside the cells: some join two cells
    assert smooth_joins > plan.n_lanes - plan.n_cells


def test_a_smooth_drive_needs_only_the_swept_outline_clear():
    """A U-turn is driven without turning in place: the body's outline swept along it must keep
    the clearance, not the whole turning circle (which would forbid U-turns near trees)."""
    safety = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    side = FOOTPRINT.half_width + 0.05
    tree = Point(5.0, 5.0 + side + 0.02).buffer(0.1)
    check = _BaseCheck(safety, tree, 0.05)
    # driving east, the tree 2 cm beyond the side clearance: fine
    assert check.sweep_ok((3.0, 5.0 - 0.1), (7.0, 5.0 - 0.1), FOOTPRINT)
    # closer than the clearance: no
    assert not check.sweep_ok((3.0, 5.0 + 0.05), (7.0, 5.0 + 0.05), FOOTPRINT)
    # the bumper ahead reaching the tree: no
    assert not check.sweep_ok((3.0, 5.0 + side + 0.02), (4.9 - FOOTPRINT.front, 5.0 + side + 0.02), FOOTPRINT)
    # base_link outside the safety zone: no
    assert not check.sweep_ok((9.0, 1.0), (10.5, 1.0), FOOTPRINT)


def test_lawn_beyond_a_passage_narrower_than_the_turning_circle_is_still_mown():
    # A hedge from the top edge leaves a 1.1 m passage at the bottom: too narrow to turn in
    # place in (the mowing domain splits in two there), wide enough to drive through.
    zones = compute_zones(Perimeter(lawns=[[(0.0, 0.0), (8.0, 0.0), (8.0, 4.0), (0.0, 4.0)]], no_go=[]), ZoneParams())
    grid = OccupancyMap.empty(width=200, height=120, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    c0, r0 = grid.world_to_cell(3.8, 1.1)
    c1, r1 = grid.world_to_cell(4.2, 5.0)
    grid.data[r0:r1, c0:c1] = OCCUPIED
    obstacles = obstacles_from_map(grid)
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), obstacles=obstacles, start=(1.0, 1.0))
    swept = LineString(plan.disc_path).buffer(CUTTER.radius)
    for half in (Polygon([(0, 0), (3.8, 0), (3.8, 4), (0, 4)]), Polygon([(4.2, 0), (8, 0), (8, 4), (4.2, 4)])):
        part = zones.cut_area.intersection(half)
        assert swept.intersection(part).area > 0.85 * part.area


def test_a_dead_end_strip_does_not_strand_the_rest_of_the_lawn():
    # The map and perimeter a demo's mapping drive saved in garden_default: the strip past the
    # cherry tree is entered by U-turns but no transit leaves it (the passage is narrower than
    # the body's half width plus clearance in the SLAM map); the plan drives back along its
    # own path instead of dropping every cell not yet mown (it covered 34 % of the cut area).
    import os
    from automow_maps.zones import load_perimeter
    from rosshaun_navigation.occupancy import load_map
    data = os.path.join(os.path.dirname(__file__), "..", "data")
    zones = compute_zones(load_perimeter(os.path.join(data, "demo_garden_perimeter.yaml")), ZoneParams())
    obstacles = obstacles_from_map(load_map(os.path.join(data, "demo_garden.yaml")))
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(overlap=0.03), obstacles=obstacles,
                    start=(CUTTER.x, 0.0))
    swept = LineString(plan.disc_path).buffer(CUTTER.radius)
    assert swept.intersection(zones.cut_area).area > 0.955 * zones.cut_area.area
    # The cells are ordered so that the strip is entered and left where transits reach: the
    # plan needs no way back along its own path (nearest-first ordering needed one) and leaves
    # nothing out.
    assert plan.skipped_cells == [] and plan.skipped_laps == 0 and sum(plan.ways_back) < 4.0


def test_a_way_driven_back_faces_back():
    # Fixed headings are keyed by path index: driving back over the points of a U-turn (a way
    # back out of a dead end) does not take the way out's headings there.
    points = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 0.0), (0.0, 0.0)]
    kinds = ["lane", "turn", "turn", "transit", "transit"]
    wps = _to_waypoints(points, kinds, CUTTER, {1: 0.0, 2: 0.0})
    assert wps[1].yaw == pytest.approx(0.0) and wps[3].yaw == pytest.approx(math.pi)
    # base_link behind the disc along the heading, both ways
    assert wps[1].x == pytest.approx(1.0 - CUTTER.x) and wps[3].x == pytest.approx(1.0 + CUTTER.x)


def test_cells_are_ordered_for_the_shortest_joins_and_dead_ends_last():
    # Three cells in a row, one variant each: 0 -> 1 -> 2 costs 2; greedy from cell 1 (start
    # nearest) would cost more. Cell 0's exit leads nowhere: it must be the last.
    inf = np.inf
    start = np.array([5.0, 1.0, 5.0])
    joins = np.array([[0.0, inf, inf],
                      [1.0, 0.0, 4.0],
                      [9.0, 1.0, 0.0]])
    order = order_cells(start, joins, variants=1)
    assert order == [(2, 0), (1, 0), (0, 0)] or order == [(1, 0), (2, 0), (0, 0)]
    assert order[-1] == (0, 0)
    # with more cells than the exact search takes, the nearest-next order still visits all once
    rng = np.random.default_rng(3)
    big = order_cells(rng.uniform(1, 9, 14 * 4), rng.uniform(1, 9, (14 * 4, 14 * 4)), variants=4, exact_limit=5)
    assert sorted(c for c, _ in big) == list(range(14))


def _order_cost(order, start, joins, variants):
    """What a cell order [(cell, variant)] costs: the first state's start plus its joins."""
    states = [c * variants + v for c, v in order]
    return start[states[0]] + sum(joins[a, b] for a, b in zip(states, states[1:]))


def test_the_exact_cell_order_is_no_longer_than_any_other():
    import itertools
    rng = np.random.default_rng(7)
    n, variants = 5, 2
    start = rng.uniform(0, 10, n * variants)
    joins = rng.uniform(0, 10, (n * variants, n * variants))

    def cost(order):
        return _order_cost(order, start, joins, variants)

    best = min(cost([(c, v) for c, v in zip(perm, vs)])
               for perm in itertools.permutations(range(n)) for vs in itertools.product(range(variants), repeat=n))
    assert cost(order_cells(start, joins, variants=variants)) == pytest.approx(best)


def test_a_lawn_no_way_reaches_is_reported_not_dropped_silently():
    # Two lawns 3 m apart with nothing to drive on between them: the start's lawn is mown, the
    # other's laps and cells are reported with the lane area they would have mown.
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (4, 0), (4, 3), (0, 3)], [(7, 0), (11, 0), (11, 3), (7, 3)]],
                                    no_go=[]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0))
    assert plan.skipped_cells and plan.skipped_laps >= 1
    assert all(p[0] < 5.5 for p in plan.disc_path)
    far = zones.cut_area.intersection(Polygon([(5.5, -1), (12, -1), (12, 4), (5.5, 4)])).area
    assert 0.5 * far < plan.skipped_area < far
    assert "unreachable" in plan_shortfall(plan) and f"{plan.skipped_area:.1f} m^2" in plan_shortfall(plan)


def test_specks_the_body_cannot_pass_between_are_one_island():
    # A trunk the SLAM map shows as two specks 0.15 m apart: the rings go round both (with one
    # ring per speck, each ring ran into the other speck and was cut short).
    from automow_planning.plan import island_laps, mow_domain
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 3), (0, 3)]], no_go=[]), ZoneParams())
    grid = OccupancyMap.empty(width=200, height=120, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    for cx in (3.9, 4.15):
        c0, r0 = grid.world_to_cell(cx - 0.05, 1.45)
        c1, r1 = grid.world_to_cell(cx + 0.05, 1.55)
        grid.data[r0:r1, c0:c1] = OCCUPIED
    obstacles = obstacles_from_map(grid)
    assert len(obstacles.geoms) == 2
    domain = mow_domain(zones.safety, zones.cut_area, CUTTER, obstacles, FOOTPRINT.turn_radius + 0.05, 0.001)
    laps, skipped = island_laps(obstacles, domain, zones.safety, CUTTER, FOOTPRINT, 0.28, 0.05)
    assert skipped == 0 and len(laps) == 2
    for lap in laps:
        ring = LineString(lap.options[0][0])
        assert ring.distance(Point(3.9, 1.5)) > 0.2 and ring.distance(Point(4.15, 1.5)) > 0.2
        xs = [p[0] for p in lap.options[0][0]]
        assert min(xs) < 3.7 and max(xs) > 4.35


def test_a_transit_turns_once_where_a_lap_corner_turns_twice():
    # At a lap's corner the disc goes into the corner along both edges (two poses, a hop between);
    # on a transit, or where it meets a lap or lane, the robot stops and turns once.
    from automow_planning.plan import _split_corners
    pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]
    lap, _, _ = _split_corners(pts, ["lap"] * 3, CORNER_SPLIT, {})
    transit, _, _ = _split_corners(pts, ["transit"] * 3, CORNER_SPLIT, {})
    into_lap, _, _ = _split_corners(pts, ["transit", "transit", "lap"], CORNER_SPLIT, {})
    assert len(lap) == 4 and len(transit) == 3 and len(into_lap) == 3
    # there it faces along the lap, so the disc starts on the lap's line
    wps = _to_waypoints(into_lap, ["transit", "transit", "lap"], CUTTER)
    assert wps[1].yaw == pytest.approx(math.pi / 2)
    assert (wps[1].x, wps[1].y) == pytest.approx((1.0, -CUTTER.x))


def test_crowded_waypoints_on_a_smooth_stretch_are_thinned_but_corners_stay():
    from automow_planning.plan import MIN_WAYPOINT_GAP, Waypoint, _without_crowding
    xs = [0.0, 0.01, 0.05, 0.10, 0.10, 0.2]
    ys = [0.0, 0.0, 0.0, 0.0, 0.0, 0.1]
    discs = [(x, y) for x, y in zip(xs, ys)]
    wps = [Waypoint(x, y, 0.0, "lap") for x, y in discs]
    wps[4] = Waypoint(0.10, 0.005, 1.0, "turn")   # the corner's way out (same disc point)
    kept, kept_discs = _without_crowding(wps, discs)
    assert [w.x for w in kept] == [0.0, 0.05, 0.10, 0.10, 0.2] and len(kept_discs) == len(kept)
    assert all(math.hypot(b.x - a.x, b.y - a.y) >= MIN_WAYPOINT_GAP or a.kind != b.kind or (da == db)
               for a, b, da, db in zip(kept, kept[1:], kept_discs, kept_discs[1:]))


def test_beyond_the_exact_search_the_cell_order_beats_nearest_next():
    # 14 cells (beyond Held-Karp's limit here): the local search's order costs no more than the
    # nearest-next order from any start it tries (clearly less than from the cheapest start
    # alone, the fallback before), and visits each cell once.
    rng = np.random.default_rng(11)
    n, variants = 14, 4
    start = rng.uniform(1, 9, n * variants)
    joins = rng.uniform(1, 9, (n * variants, n * variants))

    def cost(order):
        return _order_cost(order, start, joins, variants)

    def nearest_next(first):
        order, seen, state = [(first // variants, first % variants)], {first // variants}, first
        while len(seen) < n:
            state = min((s for s in range(n * variants) if s // variants not in seen), key=lambda s: joins[state, s])
            order.append((state // variants, state % variants))
            seen.add(state // variants)
        return order

    order = order_cells(start.copy(), joins.copy(), variants=variants, exact_limit=5)
    assert sorted(c for c, _ in order) == list(range(n))
    assert cost(order) <= min(cost(nearest_next(int(s))) for s in np.argsort(start)[:4]) + 1e-9
    assert cost(order) < cost(nearest_next(int(np.argmin(start)))) - 1.0   # what the old fallback made


def test_gap_passes_cut_what_the_plans_own_swaths_leave():
    from automow_planning.plan import _gap_fill
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (6, 0), (6, 4), (0, 4)]], no_go=[]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), start=(1.0, 1.0), footprint=FOOTPRINT)
    assert plan.fill_passes == 0   # a plain rectangle: the laps and lanes leave no gap
    # half the plan's path driven: the rest of the lawn is one gap, and the passes cut it
    half = plan.disc_path[:len(plan.disc_path) // 2]
    fill, patches = _gap_fill(half, plan.domain, zones.safety, zones.cut_area, CUTTER, PlannerParams(), None, FOOTPRINT)
    assert fill is not None and patches
    before = LineString(half).buffer(CUTTER.radius).intersection(zones.cut_area).area
    after = LineString(half + fill.disc_path).buffer(CUTTER.radius).intersection(zones.cut_area).area
    assert before < 0.8 * zones.cut_area.area and after > 0.97 * zones.cut_area.area


def test_a_strip_beside_a_bed_gets_lanes_of_its_own_along_it():
    """The lanes along a lawn's long side cross the 3 m strip beside a long bed in short
    pieces, a U-turn every 2.2 m; that strip's cell gets lanes along the strip instead (fewer
    lane ends), still joined by U-turns, inside the domain, and the swaths still cover the
    cuttable area."""
    from automow_planning.plan import perimeter_laps
    lawn = [(0, 0), (16, 0), (16, 8), (0, 8)]
    bed = [(2.0, 2.0), (13.0, 2.0), (13.0, 6.0), (2.0, 6.0)]
    zones = compute_zones(Perimeter(lawns=[lawn], no_go=[bed]), ZoneParams())
    params = PlannerParams()
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, params, start=(0.5, 0.5), footprint=FOOTPRINT)
    assert not plan.skipped_cells and not plan.skipped_laps
    assert abs(math.sin(plan.lane_angle)) < 1e-6   # along the lawn's long side
    pts = plan.disc_path
    kinds = [w.kind for w in plan.waypoints]
    lane_segments = [LineString([pts[i - 1], pts[i]]) for i in range(1, len(pts)) if kinds[i] == "lane"]
    assert len(lane_segments) == plan.n_lanes
    across = [s for s in lane_segments if abs(s.coords[1][0] - s.coords[0][0]) < 1e-6]
    # the strips beside the bed's short sides (x 0 .. 2, 13 .. 16): lanes along them, each one
    # zigzag joined by U-turns
    assert all(s.centroid.x < 2.0 or s.centroid.x > 13.0 for s in across)
    east = [s for s in across if s.centroid.x > 13.0]
    assert len(east) >= 4
    for seg in lane_segments:
        assert seg.within(plan.domain.buffer(1e-6))
    for i in range(1, len(pts) - 1):
        if kinds[i] == "lane" and any(LineString([pts[i - 1], pts[i]]).equals(s) for s in east[:-1]):
            assert kinds[i + 1] == "turn"
    # fewer lane ends than the lawn's direction gives that strip
    domain = plan.domain
    rings, lapped = perimeter_laps(domain, plan.spacing, 1, params.simplify_tolerance)
    lane_area = shrink(lapped, plan.spacing / 2)
    along = [l for l in lanes(lane_area, 0.0, plan.spacing) if 2.5 < l[0] < 5.5]
    assert len(east) < len([s for _, segs in along for s in segs if s[0] > 12.5])
    cuttable = cuttable_area(zones.cut_area, None, CUTTER, FOOTPRINT, params.body_clearance)
    target = cuttable.intersection(grow(shrink(zones.cut_area, CUTTER.radius), CUTTER.radius))
    missed = target.difference(swaths(plan.disc_path, CUTTER))
    assert missed.area < 0.01 * target.area
    assert missed.buffer(-0.035).is_empty


def _lap_leg_with_bend(after_kind):
    """A lap's straight 2 m edge heading east, then a 20 degree bend onto a segment of
    ``after_kind`` (base_link waypoints, their disc points)."""
    from automow_planning.plan import Waypoint
    bend = math.radians(20.0)
    pts = [(0.0, 0.0, 0.0, "lap"), (2.0, 0.0, 0.0, "lap"),
           (2.0 + 0.3 * math.cos(bend), 0.3 * math.sin(bend), bend, after_kind)]
    wps = [Waypoint(x, y, yaw, kind) for x, y, yaw, kind in pts]
    discs = [(w.x + CUTTER.x * math.cos(w.yaw), w.y + CUTTER.x * math.sin(w.yaw)) for w in wps]
    return wps, discs


def test_a_lap_edge_is_anchored_straight_next_to_a_smooth_bend():
    # A follower that spreads a vertex's turn over both segments would steer along the whole
    # edge; a point just short of the bend keeps the edge straight to it.
    from automow_planning.plan import BEND_ANCHOR, _bend_anchors
    wps, discs = _lap_leg_with_bend("lap")
    out, out_discs = _bend_anchors(wps, discs, CUTTER)
    assert len(out) == 4 and len(out_discs) == 4
    anchor = out[1]
    assert anchor.kind == "lap" and anchor.yaw == pytest.approx(0.0)
    assert (anchor.x, anchor.y) == pytest.approx((2.0 - BEND_ANCHOR, 0.0))
    assert out_discs[1] == pytest.approx((2.0 - BEND_ANCHOR + CUTTER.x, 0.0))
    assert out[0] == wps[0] and out[2:] == wps[1:] and out_discs[2:] == discs[1:]


def test_no_anchor_where_a_lap_edge_bends_onto_a_corner_hop_or_turns_in_place():
    # The hop into a corner swings the disc out of the cut area: the edge keeps its points, as
    # does an edge ending in a stop (the robot turns in place there; no curvature to spread).
    from automow_planning.plan import Waypoint, _bend_anchors
    wps, discs = _lap_leg_with_bend("turn")
    assert _bend_anchors(wps, discs, CUTTER) == (wps, discs)
    sharp = CORNER_SPLIT + 0.1
    wps = wps[:2] + [Waypoint(2.0 + 0.3 * math.cos(sharp), 0.3 * math.sin(sharp), sharp, "lap")]
    discs = discs[:2] + [(wps[2].x + CUTTER.x * math.cos(sharp), wps[2].y + CUTTER.x * math.sin(sharp))]
    assert _bend_anchors(wps, discs, CUTTER) == (wps, discs)
