"""Lanes that bend round a small tree: the bend's shape, and a plan over a lawn with a trunk in it."""
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon

from automow_maps.geometry import grow, shrink
from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.detour import FILLETS, bend
from automow_planning.plan import (CORNER_SPLIT, Cutter, Footprint, PlannerParams, body_conflicts, cuttable_area,
                                   obstacles_from_map, plan_mow, swaths)
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap

CUTTER = Cutter.from_dimensions(load_dimensions())
FOOTPRINT = Footprint.from_dimensions(load_dimensions())


@pytest.mark.parametrize("offset", [0.0, 0.1, -0.25, 0.4])
@pytest.mark.parametrize("fillet", FILLETS[:3])
def test_a_bend_leaves_and_rejoins_its_line_smoothly_outside_the_circle(offset, fillet):
    radius = 0.5
    way = bend(offset, radius, fillet)
    pts = np.array([p for p, _ in way])
    assert pts[0] == pytest.approx((-pts[-1][0], offset)) and pts[-1][1] == pytest.approx(offset)
    assert np.hypot(pts[:, 0], pts[:, 1]).min() >= radius - 1e-9
    # on the side of its line, and a path a robot drives facing along it, without a stop
    assert np.all(np.sign(pts[:, 1] - offset) * math.copysign(1.0, offset) >= -1e-9)
    for (a, h0), (b, h1) in zip(way[:-1], way[1:]):
        along = math.atan2(b[1] - a[1], b[0] - a[0])
        for h in (h0, h1):
            assert abs(math.atan2(math.sin(along - h), math.cos(along - h))) < CORNER_SPLIT / 2


def test_a_line_clear_of_the_circle_does_not_bend():
    assert bend(0.5, 0.5, FILLETS[0]) == [] and bend(-0.7, 0.5, FILLETS[0]) == []


def _lawn_with_trunk(cx=4.0, cy=2.6, radius=0.15):
    grid = OccupancyMap.empty(width=200, height=140, resolution=0.05, origin=(-1.0, -1.0, 0.0), value=FREE)
    xs = -1.0 + (np.arange(200) + 0.5) * 0.05
    ys = -1.0 + (np.arange(140) + 0.5) * 0.05
    gx, gy = np.meshgrid(xs, ys)
    grid.data[np.hypot(gx - cx, gy - cy) <= radius + 0.035] = OCCUPIED
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 5), (0, 5)]]), ZoneParams())
    return zones, obstacles_from_map(grid)


@pytest.fixture(scope="module")
def trunk_plan():
    zones, obstacles = _lawn_with_trunk()
    params = PlannerParams()
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, params, obstacles=obstacles, start=(1.0, 1.0))
    return zones, obstacles, params, plan


def test_lanes_bend_round_a_trunk_instead_of_splitting_the_lawn(trunk_plan):
    zones, obstacles, params, plan = trunk_plan
    assert plan.trees == 1
    assert plan.n_cells == 1   # the trunk splits no line
    # the bends pass between the hugging ring and the lanes' line; nothing comes nearer the
    # trunk than the hugging ring (the body's side plus the clearance)
    near = [p for p in plan.disc_path if Point(p).distance(Point(4.0, 2.6)) < 1.0]
    assert len(near) > 50
    hug = FOOTPRINT.half_width + params.body_clearance
    assert min(obstacles.distance(Point(p)) for p in plan.disc_path) >= hug - 0.01
    assert body_conflicts(plan.waypoints, obstacles, FOOTPRINT, params.body_clearance) == []
    assert LineString([(w.x, w.y) for w in plan.waypoints]).within(zones.safety)


def test_bent_lanes_and_the_hugging_ring_cover_the_cuttable_area(trunk_plan):
    zones, obstacles, params, plan = trunk_plan
    cuttable = cuttable_area(zones.cut_area, obstacles, CUTTER, FOOTPRINT, params.body_clearance)
    target = cuttable.intersection(grow(shrink(zones.cut_area, CUTTER.radius), CUTTER.radius))
    missed = target.difference(swaths(plan.disc_path, CUTTER))
    assert missed.area < 0.01 * target.area
    assert missed.buffer(-0.035).is_empty


def test_a_trunk_bigger_than_a_tree_still_splits_the_lanes():
    zones, obstacles = _lawn_with_trunk(radius=0.4)
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), obstacles=obstacles, start=(1.0, 1.0))
    assert plan.trees == 0 and plan.n_cells >= 3


def test_a_trunk_whose_bends_do_not_fit_keeps_its_rings():
    # 1.9 m from the west edge the trunk's hole is its own, but the lanes beside it begin too
    # near it for a bend and its lead: the lanes end at its hole and its rings are driven.
    zones, obstacles = _lawn_with_trunk(cx=1.9)
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), obstacles=obstacles, start=(1.0, 1.0))
    assert plan.trees == 0 and plan.islands >= 2
    assert body_conflicts(plan.waypoints, obstacles, FOOTPRINT, PlannerParams().body_clearance) == []


def test_a_trunk_sharing_its_hole_with_a_no_go_area_is_no_tree_to_bend_round():
    # The bed beside the trunk merges their holes in the domain: filling the hole for the bends
    # would let the lanes run across the bed.
    bed = [(4.8, 2.0), (6.0, 2.0), (6.0, 3.2), (4.8, 3.2)]
    _, obstacles = _lawn_with_trunk()
    zones = compute_zones(Perimeter(lawns=[[(0, 0), (8, 0), (8, 5), (0, 5)]], no_go=[bed]), ZoneParams())
    plan = plan_mow(zones.safety, zones.cut_area, CUTTER, PlannerParams(), obstacles=obstacles, start=(1.0, 1.0))
    assert plan.trees == 0
    assert LineString(plan.disc_path).distance(Polygon(bed)) >= CUTTER.radius + ZoneParams().cut_offset - 1e-6
