"""Dynamic window local planner (move_base.local_planner) on synthetic costmaps with an ideal
differential drive; the simulator benchmark measures it with realistic slip."""
import math

import numpy as np
import pytest

from rosshaun_navigation.move_base.costmap import Costmap, Footprint
from rosshaun_navigation.move_base.local_planner import DwaPlanner, distance_to_polyline
from rosshaun_navigation.move_base.params import CostmapParams, LocalPlannerParams, footprint_from_dimensions
from rosshaun_navigation.occupancy import OccupancyMap

DT = 0.1
WHEEL_RIM_SPEED = 0.39
SEPARATION = 0.42


def _field(width_m=16.0, height_m=8.0):
    return OccupancyMap.empty(int(width_m / 0.05), int(height_m / 0.05), 0.05, (-3.0, -4.0, 0.0), value=0)


def _local_costmap(grid):
    return Costmap(CostmapParams(rolling_window=True), Footprint.from_polygon(footprint_from_dimensions(), 0.01), grid)


def _lane(start, end, spacing=0.05):
    start, end = np.asarray(start, float), np.asarray(end, float)
    n = int(math.ceil(np.hypot(*(end - start)) / spacing))
    yaw = math.atan2(*(end - start)[::-1])
    pts = start + (end - start) * (np.arange(n + 1) / n)[:, None]
    return np.column_stack([pts, np.full(n + 1, yaw)])


def _drive(planner, costmap, pose, steps, slip=None):
    pose = np.array(pose, float)
    velocity = (0.0, 0.0)
    poses, reached = [pose.copy()], False
    for _ in range(steps):
        costmap.update_origin(pose[0], pose[1])
        costmap.update()
        result = planner.compute(tuple(pose), velocity, costmap)
        if result.goal_reached:
            reached = True
            break
        assert result.command is not None, result.reason
        v, w = result.command.v, result.command.w
        assert abs(v) + abs(w) * SEPARATION / 2 <= WHEEL_RIM_SPEED + 1e-9   # wheels' speed limit kept
        dv, dw = (1.0, 1.0) if slip is None else slip()
        pose += [v * dv * math.cos(pose[2]) * DT, v * dv * math.sin(pose[2]) * DT, w * dw * DT]
        velocity = (v, w)
        poses.append(pose.copy())
    return np.array(poses), reached


def _planner(**overrides):
    return DwaPlanner(LocalPlannerParams(**overrides), WHEEL_RIM_SPEED, SEPARATION, DT)


@pytest.mark.parametrize("heading", [0.0, math.radians(30), math.radians(-117)])
def test_follows_a_ten_metre_lane_within_millimetres(heading):
    start = np.array([0.0, 0.0])
    end = start + 10.0 * np.array([math.cos(heading), math.sin(heading)])
    grid = OccupancyMap.empty(560, 560, 0.05, (-14.0, -14.0, 0.0), value=0)
    planner, costmap = _planner(), _local_costmap(grid)
    planner.set_plan(_lane(start, end))
    # Start 4 cm beside the lane and 0.1 rad off its heading.
    normal = np.array([-math.sin(heading), math.cos(heading)])
    pose = (*(start + 0.04 * normal), heading + 0.1)
    poses, reached = _drive(planner, costmap, pose, 600)
    assert reached
    cross = distance_to_polyline(poses[:, :2], np.vstack([start, end]))
    along = (poses[:, :2] - start) @ np.array([math.cos(heading), math.sin(heading)])
    settled = cross[(along > 2.0) & (along < 9.0)]
    assert np.sqrt(np.mean(settled ** 2)) < 0.005
    assert cross.max() < 0.06
    assert np.hypot(*(poses[-1, :2] - end)) <= LocalPlannerParams().xy_goal_tolerance
    assert abs((poses[-1, 2] - heading + math.pi) % (2 * math.pi) - math.pi) <= LocalPlannerParams().yaw_goal_tolerance


def test_lane_with_wheel_slip_stays_within_two_centimetres():
    rng = np.random.default_rng(7)
    planner, costmap = _planner(), _local_costmap(_field())
    planner.set_plan(_lane((0.0, 0.0), (10.0, 0.0)))
    bias = 1.0 + rng.normal(0.0, 0.01)

    def slip():   # a biased, noisy drive: 1 % speed error, 3 % yaw-rate noise and a constant yaw drift
        return bias * (1.0 + rng.normal(0.0, 0.01)), 1.0 + rng.normal(0.0, 0.03)

    poses, reached = _drive(planner, costmap, (0.0, 0.0, 0.0), 600, slip)
    assert reached
    lane = poses[(poses[:, 0] > 1.0) & (poses[:, 0] < 9.0)]
    assert np.sqrt(np.mean(lane[:, 1] ** 2)) < 0.02


def test_turns_in_place_towards_a_lane_behind_it_without_overshooting():
    planner, costmap = _planner(), _local_costmap(_field())
    planner.set_plan(_lane((0.0, 0.0), (-4.0, 0.0)))
    poses, reached = _drive(planner, costmap, (0.0, 0.0, 0.0), 400)
    assert reached
    first_move = np.argmax(np.hypot(poses[:, 0], poses[:, 1]) > 0.02)
    assert abs(abs(poses[first_move, 2]) - math.pi) < LocalPlannerParams().max_heading_error


def test_turns_the_long_way_round_when_the_short_way_would_hit_an_obstacle():
    planner, costmap = _planner(), _local_costmap(_field())
    heading = math.radians(-100.0)
    planner.set_plan(_lane((0.0, 0.0), (4.0 * math.cos(heading), 4.0 * math.sin(heading))))
    post = (0.49 * math.cos(math.radians(-60)), 0.49 * math.sin(math.radians(-60)))  # in the clockwise sweep
    pose, velocity, turned = np.zeros(3), (0.0, 0.0), []
    limit = LocalPlannerParams().max_heading_error
    for _ in range(120):
        if abs((pose[2] - heading + math.pi) % (2 * math.pi) - math.pi) < limit:
            break       # from here on the dynamic window drives
        costmap.mark_points([post[0]], [post[1]])
        costmap.update()
        result = planner.compute(tuple(pose), velocity, costmap)
        assert result.command is not None, result.reason
        v, w = result.command.v, result.command.w
        turned.append(w)
        pose += [0.0, 0.0, w * DT]
        velocity = (v, w)
        assert not costmap.footprint_collides([pose])[0]
    assert min(turned) >= 0.0 and max(turned) > 0.0     # counter-clockwise, never back and forth
    assert abs((pose[2] - heading + math.pi) % (2 * math.pi) - math.pi) < limit
    assert sum(turned) * DT > math.pi                    # the long way: more than half a turn


def test_rotates_to_goal_yaw_once_inside_tolerance_and_stops():
    planner, costmap = _planner(), _local_costmap(_field())
    plan = _lane((0.0, 0.0), (1.0, 0.0))
    plan[-1, 2] = math.pi / 2
    planner.set_plan(plan)
    poses, reached = _drive(planner, costmap, (0.0, 0.0, 0.0), 300)
    assert reached
    assert abs(poses[-1, 2] - math.pi / 2) <= LocalPlannerParams().yaw_goal_tolerance
    # No rocking about the goal yaw: the heading approaches it from one side.
    turning = np.diff(poses[-40:, 2])
    assert (turning >= -1e-9).all()


def test_refuses_trajectories_into_an_obstacle():
    grid = _field()
    grid.data[:, int((1.0 + 3.0) / 0.05):int((1.2 + 3.0) / 0.05)] = 100   # a wall across at x = 1.0 .. 1.2 m
    planner, costmap = _planner(), _local_costmap(grid)
    planner.set_plan(_lane((0.0, 0.0), (3.0, 0.0)))
    pose = np.array([0.0, 0.0, 0.0])
    velocity = (0.0, 0.0)
    for _ in range(200):
        costmap.update_origin(pose[0], pose[1])
        costmap.update()
        result = planner.compute(tuple(pose), velocity, costmap)
        if result.command is None:
            break
        v, w = result.command.v, result.command.w
        pose += [v * math.cos(pose[2]) * DT, v * math.sin(pose[2]) * DT, w * DT]
        velocity = (v, w)
        assert not costmap.footprint_collides([pose])[0]
    assert result.command is None and "collides" in result.reason
    assert pose[0] < 1.0 - 0.43


def test_distance_to_polyline():
    line = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    d = distance_to_polyline(np.array([[1.0, 0.5], [3.0, 1.0], [-1.0, 0.0]]), line)
    assert d == pytest.approx([0.5, 1.0, 1.0])


@pytest.mark.parametrize("ahead", [0.25, 0.35, 0.45])
def test_cruises_on_towards_a_goal_ahead_until_it_must_brake(ahead):
    # a chained line goal 0.25-0.45 m ahead: the robot keeps max_vel_x (a rollout past the goal
    # is scored to its closest approach: the robot brakes there, it does not drive on past it)
    cm = _local_costmap(_field())
    planner = _planner()
    planner.set_plan(_lane((0.0, 0.0), (ahead, 0.0)))
    cm.update_origin(0.0, 0.0)
    cm.update()
    result = planner.compute((0.0, 0.0, 0.0), (0.3, 0.0), cm)
    assert result.command.v == pytest.approx(0.3)
    assert abs(result.command.w) < 0.05


def test_brakes_for_a_goal_it_has_driven_past():
    # the next goal of a U-turn lies 0.6 m behind the robot cruising at 0.27 m/s: it slows down
    # (every forward rollout moves away from the goal) instead of driving on at full speed
    cm = _local_costmap(_field())
    planner = _planner()
    planner.set_plan(_lane((0.0, 0.0), (-0.6, 0.0)))
    pose, velocity = np.zeros(3), (0.27, 0.0)
    for _ in range(10):
        cm.update_origin(pose[0], pose[1])
        cm.update()
        result = planner.compute(tuple(pose), velocity, cm)
        v, w = (result.command.v, result.command.w) if result.command is not None else (0.0, 0.0)
        assert v <= velocity[0] + 1e-9
        pose += [v * math.cos(pose[2]) * DT, v * math.sin(pose[2]) * DT, w * DT]
        velocity = (v, w)
    assert velocity[0] < 0.05 and pose[0] < 0.2      # stopped within its braking distance
