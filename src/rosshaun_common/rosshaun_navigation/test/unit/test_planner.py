"""Global planner: optimality on small grids, tolerance, failures (move_base.global_planner)."""
import heapq
import math

import numpy as np
import pytest

from rosshaun_navigation.move_base.costmap import INSCRIBED, LETHAL, Costmap, Footprint
from rosshaun_navigation.move_base.global_planner import GlobalPlanner, PlanningError
from rosshaun_navigation.move_base.params import CostmapParams, PlannerParams
from rosshaun_navigation.occupancy import OccupancyMap

RES = 0.1


def _costmap(occupancy, inflation_radius=0.0, robot_radius=0.05):
    grid = OccupancyMap(occupancy, RES, (0.0, 0.0, 0.0))
    return Costmap(CostmapParams(inflation_radius=inflation_radius), Footprint.circle(robot_radius), grid)


def _reference_dijkstra(costs, start, goal, neutral, factor):
    """Plain heapq Dijkstra over the 8-connected grid with navfn-style step costs."""
    h, w = costs.shape
    dist = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, (r, c) = heapq.heappop(queue)
        if (r, c) == goal:
            return d
        if d > dist[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                nr, nc = r + dr, c + dc
                if (dr or dc) and 0 <= nr < h and 0 <= nc < w and costs[nr, nc] < INSCRIBED:
                    nd = d + math.hypot(dr, dc) * (neutral + factor * costs[nr, nc])
                    if nd < dist.get((nr, nc), math.inf):
                        dist[(nr, nc)] = nd
                        heapq.heappush(queue, (nd, (nr, nc)))
    return math.inf


def _length(poses):
    return float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_plan_cost_equals_reference_dijkstra_on_random_grids(seed):
    rng = np.random.default_rng(seed)
    occupancy = np.where(rng.random((18, 22)) < 0.22, 100, 0).astype(np.int8)
    occupancy[1, 1] = occupancy[16, 20] = 0
    cm = _costmap(occupancy, inflation_radius=0.25)
    params = PlannerParams(default_tolerance=0.0)
    start, goal = cm.cell_to_world(1, 1), cm.cell_to_world(20, 16)
    expected = _reference_dijkstra(cm.costs.astype(float), (1, 1), (16, 20), params.neutral_cost, params.cost_factor)
    planner = GlobalPlanner(params)
    if math.isinf(expected):
        with pytest.raises(PlanningError):
            planner.make_plan(cm, start, (goal[0], goal[1], 0.0))
        return
    plan = planner.make_plan(cm, start, (goal[0], goal[1], 0.0))
    assert plan.cost == pytest.approx(expected)
    # The straightened path never enters a cell the planner must not use.
    assert (cm.cost_at(plan.poses[:, 0], plan.poses[:, 1]) < INSCRIBED).all()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_short_plans_on_a_large_grid_cost_what_the_whole_grid_search_gives(seed):
    # 12 x 10 m at 0.1 m: short goals are searched in a window round start and goal first
    rng = np.random.default_rng(seed)
    occupancy = np.where(rng.random((100, 120)) < 0.2, 100, 0).astype(np.int8)
    occupancy[44:57, 25:36] = 0                          # clear ground either side of ...
    occupancy[50, 10:110] = 100                          # ... a long wall with one gap, far east
    occupancy[50, 100] = 0
    cm = _costmap(occupancy, inflation_radius=0.25)
    costs = cm.costs.astype(float)
    pairs = [((30, 45), (30, 55))]                       # across the wall: round by the gap, 7 m off
    free_rows, free_cols = np.nonzero(costs[10:40, 20:100] < INSCRIBED)
    while len(pairs) < 5:
        k = rng.integers(len(free_rows))
        sr, sc = free_rows[k] + 10, free_cols[k] + 20
        gr, gc = sr + rng.integers(-8, 9), sc + rng.integers(-8, 9)
        if costs[gr, gc] < INSCRIBED:
            pairs.append(((sc, sr), (gc, gr)))
    params = PlannerParams(default_tolerance=0.0)
    planner = GlobalPlanner(params)
    for (sc, sr), (gc, gr) in pairs:
        expected = _reference_dijkstra(costs, (sr, sc), (gr, gc), params.neutral_cost, params.cost_factor)
        start, goal = cm.cell_to_world(sc, sr), cm.cell_to_world(gc, gr)
        if math.isinf(expected):
            with pytest.raises(PlanningError):
                planner.make_plan(cm, start, (goal[0], goal[1], 0.0))
            continue
        assert planner.make_plan(cm, start, (goal[0], goal[1], 0.0)).cost == pytest.approx(expected)


def test_open_grid_gives_the_straight_line():
    cm = _costmap(np.zeros((40, 60), np.int8))
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, (0.52, 0.73), (5.31, 3.05, 0.4))
    expected = math.hypot(5.31 - 0.52, 3.05 - 0.73)
    assert _length(plan.poses) == pytest.approx(expected, rel=1e-6)
    # Every pose lies on the line from start to goal.
    direction = np.array([5.31 - 0.52, 3.05 - 0.73]) / expected
    offsets = plan.poses[:, :2] - np.array([0.52, 0.73])
    assert np.abs(offsets[:, 0] * direction[1] - offsets[:, 1] * direction[0]).max() < 1e-9
    assert plan.poses[-1, 2] == pytest.approx(0.4)
    assert np.hypot(*np.diff(plan.poses[:, :2], axis=0).T).max() <= RES + 1e-9


def test_path_through_a_gap_is_near_the_geometric_shortest():
    occupancy = np.zeros((40, 40), np.int8)
    occupancy[:, 20] = 100
    occupancy[30:33, 20] = 0          # a gap three cells wide, centred at y = 3.15 m
    cm = _costmap(occupancy)
    start, goal = (0.55, 0.55), (3.55, 0.55, 0.0)
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, start, goal)
    gap = np.array([2.05, 3.15])
    shortest = 2 * math.hypot(*(gap - np.array(start)))   # via the gap's centre
    assert shortest * 0.97 < _length(plan.poses) < shortest * 1.05
    crossing = plan.poses[np.argmin(np.abs(plan.poses[:, 0] - 2.05))]
    assert 3.0 <= crossing[1] <= 3.3


def test_plan_prefers_distance_from_obstacles_when_there_is_room():
    occupancy = np.zeros((30, 60), np.int8)
    occupancy[0:13, 30] = 100          # a wall from below up to y = 1.3 m, passable above
    cm = _costmap(occupancy, inflation_radius=0.6, robot_radius=0.1)
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, (0.5, 0.5), (5.5, 0.5, 0.0))
    crossing = plan.poses[np.argmin(np.abs(plan.poses[:, 0] - 3.05))]
    assert crossing[1] > 1.3 + 0.2   # keeps clear of the wall's tip, not grazing it


def test_goal_inside_obstacle_moves_to_nearest_free_cell_within_tolerance():
    occupancy = np.zeros((30, 30), np.int8)
    occupancy[10:20, 10:20] = 100
    cm = _costmap(occupancy)
    goal = (1.5, 1.5, 0.0)   # middle of the block, 0.5 m from its edge
    with pytest.raises(PlanningError, match="is in an obstacle"):
        GlobalPlanner(PlannerParams(default_tolerance=0.3)).make_plan(cm, (0.2, 0.2), goal)
    plan = GlobalPlanner(PlannerParams(default_tolerance=0.8)).make_plan(cm, (0.2, 0.2), goal)
    end = plan.poses[-1]
    assert cm.cost_at(end[0], end[1])[()] < INSCRIBED
    assert plan.goal_moved == pytest.approx(math.hypot(end[0] - 1.5, end[1] - 1.5))
    assert 0.5 <= plan.goal_moved <= 0.8
    # tolerance from GetPlan overrides the default
    plan = GlobalPlanner(PlannerParams(default_tolerance=0.0)).make_plan(cm, (0.2, 0.2), goal, tolerance=0.8)
    assert plan.goal_moved <= 0.8


def test_enclosed_goal_cannot_be_reached():
    occupancy = np.zeros((30, 30), np.int8)
    occupancy[10, 10:21] = occupancy[20, 10:21] = 100
    occupancy[10:21, 10] = occupancy[10:21, 20] = 100
    cm = _costmap(occupancy)
    with pytest.raises(PlanningError, match="cannot be reached"):
        GlobalPlanner(PlannerParams(default_tolerance=0.2)).make_plan(cm, (0.2, 0.2), (1.55, 1.55, 0.0))


def test_goal_off_the_map_is_a_static_failure():
    cm = _costmap(np.zeros((10, 10), np.int8))
    with pytest.raises(PlanningError, match="off the global costmap") as err:
        GlobalPlanner(PlannerParams()).make_plan(cm, (0.2, 0.2), (5.0, 5.0, 0.0))
    assert err.value.static


def test_robot_in_inflated_zone_can_still_leave_it():
    occupancy = np.zeros((30, 30), np.int8)
    occupancy[:, 14] = 100
    cm = _costmap(occupancy, inflation_radius=0.4, robot_radius=0.15)
    start = (1.3, 1.5)   # 0.1 m from the wall, inside the inscribed radius
    assert cm.cost_at(*start)[()] == INSCRIBED
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, start, (0.3, 1.5, 0.0))
    assert plan.poses[-1, 0] == pytest.approx(0.3)
    assert cm.cost_at(*start)[()] != LETHAL


def test_plan_goes_round_a_keepout_area_and_out_of_it():
    occupancy = np.zeros((30, 30), np.int8)
    cm = _costmap(occupancy, robot_radius=0.15)
    mask = OccupancyMap(np.zeros((30, 30), np.int8), RES, (0.0, 0.0, 0.0))
    mask.data[5:25, 10:20] = 100                        # x 1.0-2.0, y 0.5-2.5 closed to the centre
    cm.set_keepout(mask)
    cm.update()
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, (0.5, 1.5), (2.5, 1.5, 0.0))
    centre_costs = cm.cost_at(plan.poses[1:-1, 0], plan.poses[1:-1, 1])
    assert (centre_costs < INSCRIBED).all()
    assert plan.poses[:, 1].max() > 2.5 or plan.poses[:, 1].min() < 0.5
    # a start whose estimate strayed 0.1 m into the keepout still gets a plan out of it
    out = GlobalPlanner(PlannerParams()).make_plan(cm, (1.05, 1.5), (0.5, 1.5, 0.0))
    assert out.poses[-1, 0] == pytest.approx(0.5)


def _lawn_with_keepout_south(escape_distance=1.0):
    """A 4 x 4 m map whose strip y < 1.5 m is kept out, with a 0.6 m wide no-go bed (x 2.0-2.6,
    y 1.5-3.5) kept out too: it joins the southern strip."""
    cm = Costmap(CostmapParams(escape_distance=escape_distance), Footprint.circle(0.15),
                 OccupancyMap(np.zeros((40, 40), np.int8), RES, (0.0, 0.0, 0.0)))
    mask = OccupancyMap(np.zeros((40, 40), np.int8), RES, (0.0, 0.0, 0.0))
    mask.data[:15, :] = 100
    mask.data[15:35, 20:26] = 100
    cm.set_keepout(mask)
    cm.update()
    return cm


def test_a_start_deep_in_a_keepout_area_leaves_it_by_the_shortest_way():
    cm = _lawn_with_keepout_south()
    start = (1.0, 0.85)                                 # 0.6 m into the kept-out strip
    assert cm.escape_depth(*start) == pytest.approx(0.7)   # its cell to the nearest open cell
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, start, (1.0, 3.0, 0.0))
    assert plan.poses[-1, :2] == pytest.approx((1.0, 3.0))
    # straight north out of it: never deeper in than the start, never sideways along the strip
    depths = cm.depth_at(plan.poses[:, 0], plan.poses[:, 1])
    assert np.all(np.diff(depths) <= 0.5 * RES + 1e-9)
    assert np.abs(plan.poses[:, 0] - 1.0).max() < 0.1


def test_a_start_in_a_keepout_area_does_not_cut_across_a_no_go_bed():
    cm = _lawn_with_keepout_south()
    # 0.6 m deep below the bed's west edge; the goal is east of the bed, which is 0.6 m wide:
    # the way out is north to y 1.5, then round the bed's north end
    plan = GlobalPlanner(PlannerParams()).make_plan(cm, (1.9, 0.85), (2.9, 2.0, 0.0))
    on_bed = (plan.poses[:, 0] > 2.05) & (plan.poses[:, 0] < 2.55) & (plan.poses[:, 1] > 1.55) & (plan.poses[:, 1] < 3.45)
    assert not on_bed.any()
    assert plan.poses[:, 1].max() > 3.5


def test_a_start_deeper_than_escape_distance_gets_no_plan():
    cm = _lawn_with_keepout_south(escape_distance=0.5)
    assert cm.escape_depth(1.0, 0.85) == 0.0
    with pytest.raises(PlanningError, match="cannot be reached"):
        GlobalPlanner(PlannerParams()).make_plan(cm, (1.0, 0.85), (1.0, 3.0, 0.0))
