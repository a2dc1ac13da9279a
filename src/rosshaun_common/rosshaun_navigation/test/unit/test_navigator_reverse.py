"""move_base's straight reverse leg (navigator + local_planner.StraightReverse): a goal straight
behind the robot, facing its heading, is backed up to along the line where the way back is free;
otherwise, or once it becomes blocked, the goal is planned for as any other. Ideal kinematics."""
import math

import numpy as np
import pytest

from rosshaun_navigation.move_base.costmap import Costmap, Footprint
from rosshaun_navigation.move_base.global_planner import GlobalPlanner
from rosshaun_navigation.move_base.local_planner import DwaPlanner, StraightReverse, straight_reverse_distance
from rosshaun_navigation.move_base.navigator import GoalStatus, Navigator
from rosshaun_navigation.move_base.params import (CostmapParams, LocalPlannerParams, MoveBaseParams, ParameterError,
                                                  PlannerParams, footprint_from_dimensions)
from rosshaun_navigation.occupancy import OccupancyMap

DT = 0.1


class World:
    """An open map, both costmaps, the navigator and an ideal differential drive."""

    def __init__(self, **params):
        grid = OccupancyMap(np.zeros((80, 120), np.int8), 0.05, (0.0, 0.0, 0.0))
        fp = Footprint.from_polygon(footprint_from_dimensions(), 0.01)
        self.global_costmap = Costmap(CostmapParams(), fp, grid)
        self.local_costmap = Costmap(CostmapParams(rolling_window=True), fp, grid)
        controller = DwaPlanner(LocalPlannerParams(), 0.39, 0.42, DT)
        self.log = []
        self.nav = Navigator(MoveBaseParams(**params), self.global_costmap, self.local_costmap,
                             GlobalPlanner(PlannerParams()), controller, fp, self.log.append)
        self.now = 0.0
        self.pose = np.zeros(3)
        self.velocity = (0.0, 0.0)
        self.moves = []

    def run(self, seconds, on_step=None):
        for _ in range(int(seconds / DT)):
            self.local_costmap.update_origin(self.pose[0], self.pose[1])
            self.local_costmap.update()
            result = self.nav.step(self.now, tuple(self.pose), tuple(self.pose), self.velocity)
            if result.status != GoalStatus.ACTIVE:
                return result
            v, w = result.v, result.w
            self.moves.append((v, w))
            self.pose += [v * math.cos(self.pose[2]) * DT, v * math.sin(self.pose[2]) * DT, w * DT]
            self.velocity = (v, w)
            self.now += DT
            if on_step:
                on_step(self)
        return result


def test_straight_reverse_distance_only_for_goals_behind_on_the_line_facing_the_same_way():
    pose = (2.0, 1.0, math.pi / 2)
    behind = (2.0, -0.5, math.pi / 2)
    assert straight_reverse_distance(pose, behind, 3.0, 0.1, 0.2) == pytest.approx(1.5)
    assert straight_reverse_distance(pose, (2.0, 2.5, math.pi / 2), 3.0, 0.1, 0.2) is None    # ahead
    assert straight_reverse_distance(pose, (2.0, -2.5, math.pi / 2), 3.0, 0.1, 0.2) is None   # too far
    assert straight_reverse_distance(pose, (2.2, -0.5, math.pi / 2), 3.0, 0.1, 0.2) is None   # beside
    assert straight_reverse_distance(pose, (2.0, -0.5, 0.0), 3.0, 0.1, 0.2) is None           # turned


def test_straight_reverse_holds_the_line_and_stops_on_the_goal():
    params = LocalPlannerParams()
    rev = StraightReverse(params, 0.15, 0.39, 0.42, 0.1)
    goal = (0.0, 0.0, 0.0)
    pose, velocity = np.array([1.2, 0.05, 0.1]), (0.0, 0.0)
    for _ in range(400):
        if rev.remaining(pose, goal) <= rev.DONE:
            break
        v, w = rev.compute(tuple(pose), velocity, goal)
        assert v <= 0.0 and abs(v - velocity[0]) <= params.acc_lim_x * 0.1 + 1e-9
        pose += [v * math.cos(pose[2]) * 0.1, v * math.sin(pose[2]) * 0.1, w * 0.1]
        velocity = (v, w)
    assert math.hypot(pose[0], pose[1]) < 0.02 and abs(pose[2]) < 0.05
    assert abs(velocity[0]) <= 2 * params.acc_lim_x * 0.1   # stops within two cycles


def test_a_goal_straight_behind_is_backed_up_to_without_turning():
    world = World()
    world.pose[:] = (4.0, 2.0, 0.0)
    world.nav.set_goal(0.0, (2.5, 2.0, 0.0))
    result = world.run(60)
    assert result.status == GoalStatus.SUCCEEDED
    assert math.hypot(world.pose[0] - 2.5, world.pose[1] - 2.0) <= LocalPlannerParams().xy_goal_tolerance
    assert abs(world.pose[2]) < 0.05
    assert all(v <= 0.0 for v, _ in world.moves) and max(abs(w) for _, w in world.moves) < 0.1
    assert min(v for v, _ in world.moves) >= -MoveBaseParams().straight_reverse_speed - 1e-9


def _wall_behind(world, x):
    """Lethal cells across the line behind the robot at ``x`` (in the static map, both costmaps)."""
    world.local_costmap.update_origin(world.pose[0], world.pose[1])
    for costmap in (world.global_costmap, world.local_costmap):
        ys = np.arange(1.5, 2.5, 0.02)
        costmap.mark_points(np.full(len(ys), x), ys)
        costmap.update()


def test_a_goal_behind_an_obstacle_is_not_backed_up_to():
    world = World()
    world.pose[:] = (4.0, 2.0, 0.0)
    _wall_behind(world, 3.3)
    world.nav.set_goal(0.0, (2.5, 2.0, 0.0))
    world.run(5)
    assert any("the way back is blocked" in line for line in world.log)
    assert all(v >= 0.0 for v, _ in world.moves)   # the local planner drives forward only


def test_backing_up_stops_where_an_obstacle_appears_behind():
    world = World()
    world.pose[:] = (4.5, 2.0, 0.0)
    world.nav.set_goal(0.0, (2.0, 2.0, 0.0))
    rear = -min(p[0] for p in world.nav.footprint.polygon)

    def wall_after_a_second(w):
        if abs(w.now - 1.0) < 1e-6:
            _wall_behind(w, w.pose[0] - rear - 0.5)
            w.wall = w.pose[0] - rear - 0.5

    world.run(6, wall_after_a_second)
    assert any("short: the way back is blocked" in line for line in world.log)
    # never backed the footprint's rear onto the wall
    assert world.pose[0] - rear > world.wall


@pytest.mark.parametrize("params, goal", [({}, (2.5, 2.0, 0.6)), ({"straight_reverse_max_distance": 0.0},
                                                                 (2.5, 2.0, 0.0)),
                                          ({}, (3.95, 2.0, 0.0))])   # within xy_goal_tolerance
def test_other_goals_behind_are_planned_for_forwards(params, goal):
    world = World(**params)
    world.pose[:] = (4.0, 2.0, 0.0)
    world.nav.set_goal(0.0, goal)
    result = world.run(120)
    assert result.status == GoalStatus.SUCCEEDED
    assert all(v >= 0.0 for v, _ in world.moves)


def test_reverse_parameters_are_validated_by_name():
    with pytest.raises(ParameterError, match="straight_reverse_max_distance"):
        MoveBaseParams.from_params(lambda n, d: -1.0 if n == "straight_reverse_max_distance" else d)
    with pytest.raises(ParameterError, match="straight_reverse_speed"):
        MoveBaseParams.from_params(lambda n, d: 0.0 if n == "straight_reverse_speed" else d)
