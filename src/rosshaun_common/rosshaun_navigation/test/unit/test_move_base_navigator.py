"""move_base's state machine (move_base.navigator): goals reached, oscillation detection,
recoveries, the bumper back-off and the reason in every abort; the straight reverse leg
(local_planner.StraightReverse): a goal straight behind the robot, facing its heading, is backed
up to along the line where the way back is free, otherwise, or once it becomes blocked, planned
for as any other. Ideal kinematics, synthetic maps."""
import math

import numpy as np
import pytest

from rosshaun_navigation.move_base.costmap import Costmap, Footprint
from rosshaun_navigation.move_base.global_planner import GlobalPlanner
from rosshaun_navigation.move_base.local_planner import DwaPlanner, StraightReverse, straight_reverse_distance
from rosshaun_navigation.move_base.navigator import GoalStatus, Navigator
from rosshaun_navigation.move_base.params import (CostmapParams, LocalPlannerParams, MoveBaseParams, ParameterError,
                                                  PlannerParams, footprint_from_dimensions)
from rosshaun_navigation.move_base.recovery import OscillationDetector
from rosshaun_navigation.occupancy import OccupancyMap

DT = 0.1


def test_oscillation_detector_needs_distance_within_timeout():
    det = OscillationDetector(timeout=10.0, distance=0.5)
    det.reset(0.0)
    det.update(0.0, (0.0, 0.0, 0.0))
    for i in range(1, 100):                     # rocking back and forth by 0.4 m for 9.9 s
        det.update(i * 0.1, (0.4 * (i % 2), 0.0, i * 0.3))
    assert not det.oscillating(9.9)
    assert det.oscillating(10.1)
    assert det.update(10.2, (0.6, 0.0, 0.0))    # then real progress resets it
    assert not det.oscillating(15.0)
    assert not OscillationDetector(timeout=0.0, distance=0.5).oscillating(1e9)   # 0 disables


class World:
    """A map, both costmaps, the navigator and an ideal differential drive."""

    def __init__(self, occupancy, origin=(0.0, 0.0), **params):
        grid = OccupancyMap(occupancy, 0.05, (origin[0], origin[1], 0.0))
        fp = Footprint.from_polygon(footprint_from_dimensions(), 0.01)
        self.global_costmap = Costmap(CostmapParams(), fp, grid)
        self.local_costmap = Costmap(CostmapParams(rolling_window=True), fp, grid)
        self.params = MoveBaseParams(**params)
        controller = DwaPlanner(LocalPlannerParams(), 0.39, 0.42, DT)
        self.log = []
        self.nav = Navigator(self.params, self.global_costmap, self.local_costmap, GlobalPlanner(PlannerParams()),
                             controller, fp, self.log.append)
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


def _open(width=120, height=80):
    return np.zeros((height, width), np.int8)


def test_goal_is_reached_and_reported():
    world = World(_open())
    world.pose[:] = (1.0, 1.0, 0.0)
    world.nav.set_goal(0.0, (4.5, 2.5, math.pi / 2))
    result = world.run(120)
    assert result.status == GoalStatus.SUCCEEDED and result.text == "Goal reached."
    assert math.hypot(world.pose[0] - 4.5, world.pose[1] - 2.5) <= LocalPlannerParams().xy_goal_tolerance
    assert len(world.nav.global_plan) == 0


def test_goal_off_the_map_aborts_after_planner_patience_without_recoveries():
    world = World(_open(), planner_patience=2.0)
    world.pose[:] = (1.0, 1.0, 0.0)
    world.nav.set_goal(0.0, (40.0, 1.0, 0.0))
    result = world.run(60)
    assert result.status == GoalStatus.ABORTED
    assert "off the global costmap" in result.text and "clearing sensed obstacles cannot help" in result.text
    assert 2.0 < world.now <= 2.0 + 3 * DT
    assert all(v == 0.0 and w == 0.0 for v, w in world.moves)


def test_goal_cut_off_by_sensed_obstacles_runs_recoveries_then_aborts_with_reasons():
    world = World(_open(), planner_patience=1.0, oscillation_timeout=0.0)
    world.pose[:] = (1.0, 2.0, 0.0)
    # A ring of sensed (not mapped) obstacles around the goal, farther than conservative_reset_dist.
    angles = np.linspace(0, 2 * math.pi, 400)
    for costmap in (world.global_costmap, world.local_costmap):
        costmap.mark_points(5.0 + 0.6 * np.cos(angles), 2.0 + 0.6 * np.sin(angles))
        costmap.update()
    world.nav.set_goal(0.0, (5.0, 2.0, 0.0))
    marks_again = []

    def remark(w):   # the sensors see the ring again after every clearing
        if w.global_costmap.cost_at(5.6, 2.0)[()] != 254:
            marks_again.append(w.now)
            for costmap in (w.global_costmap, w.local_costmap):
                costmap.mark_points(5.0 + 0.6 * np.cos(angles), 2.0 + 0.6 * np.sin(angles))
                costmap.update()

    result = world.run(200, remark)
    assert result.status == GoalStatus.ABORTED
    assert "cannot be reached" in result.text and "even after every recovery behaviour" in result.text
    for name in ("conservative_reset", "rotate_recovery", "aggressive_reset"):
        assert name in result.text
    assert "turned once in place" in result.text
    assert marks_again  # the aggressive reset cleared the ring, and the planner still found no way


def test_oscillation_triggers_recoveries():
    world = World(_open(), oscillation_timeout=3.0, oscillation_distance=0.5, clearing_rotation_allowed=False,
                  recovery_behavior_enabled=False)
    world.pose[:] = (1.0, 2.0, 0.0)
    world.nav.set_goal(0.0, (5.0, 2.0, 0.0))

    def stuck(w):   # the wheels spin but the robot does not move (stuck in mud)
        w.pose[:2] = (1.0, 2.0)

    result = world.run(30, stuck)
    assert result.status == GoalStatus.ABORTED
    assert "oscillation" in result.text and "recovery behaviours are disabled" in result.text
    assert 3.0 < world.now < 3.0 + 3 * DT


def test_rotate_recovery_skipped_in_clutter():
    occupancy = _open()
    world = World(occupancy, planner_patience=0.5, oscillation_timeout=0.0)
    world.pose[:] = (2.0, 2.0, 0.0)
    # Clutter within the turning circle (behind the robot, beside it) and the goal sealed off.
    pts_x = np.array([2.0 - 0.35, 2.0 + 0.1, 2.0 + 0.1])
    pts_y = np.array([2.0, 2.0 + 0.36, 2.0 - 0.36])
    ring = np.linspace(0, 2 * math.pi, 400)
    for costmap in (world.global_costmap, world.local_costmap):
        costmap.mark_points(pts_x, pts_y)
        costmap.mark_points(5.0 + 0.6 * np.cos(ring), 2.0 + 0.6 * np.sin(ring))
        costmap.update()
    world.nav.set_goal(0.0, (5.0, 2.0, 0.0))

    def remark(w):   # the sensors see everything again after each clearing
        for costmap in (w.global_costmap, w.local_costmap):
            costmap.mark_points(pts_x, pts_y)
            costmap.mark_points(5.0 + 0.6 * np.cos(ring), 2.0 + 0.6 * np.sin(ring))
            costmap.update()

    result = world.run(60, remark)
    assert result.status == GoalStatus.ABORTED
    assert "skipped: an obstacle is within the turning circle" in result.text
    assert all(w == 0.0 for _, w in world.moves)  # it never turned on the spot


def test_bumper_contact_backs_off_marks_the_obstacle_and_goes_round():
    world = World(_open(160, 80))
    world.pose[:] = (1.0, 2.0, 0.0)
    world.nav.set_goal(0.0, (6.5, 2.0, 0.0))
    box = (3.5, 2.0)   # a low box no sensor sees: only the bumper finds it
    hits = []

    def bumper(w):
        front = w.pose[:2] + 0.44 * np.array([math.cos(w.pose[2]), math.sin(w.pose[2])])
        if np.abs(front - box).max() < 0.1 and not hits:
            hits.append(w.pose.copy())
            w.nav.bumper_contact()

    result = world.run(200, bumper)
    assert hits, "the robot never reached the box"
    assert result.status == GoalStatus.SUCCEEDED
    backed = [v for v, _ in world.moves if v < 0]
    assert backed and min(backed) == pytest.approx(-MoveBaseParams().back_off_speed)
    xs, ys = np.meshgrid(np.linspace(box[0] - 0.1, box[0] + 0.1, 9), np.linspace(box[1] - 0.1, box[1] + 0.1, 9))
    assert (world.global_costmap.cost_at(xs, ys) == 254).any()   # the bumper's mark stays


def test_cancel_stops_and_idles():
    world = World(_open())
    world.pose[:] = (1.0, 1.0, 0.0)
    world.nav.set_goal(0.0, (4.0, 1.0, 0.0))
    world.run(2)
    world.nav.cancel()
    result = world.nav.step(world.now, tuple(world.pose), tuple(world.pose), world.velocity)
    assert result.status == GoalStatus.IDLE and (result.v, result.w) == (0.0, 0.0)


def _backing_up(costmap, pose, back_off):
    """Steps a BackOff on an ideal drive until it is done; (distance backed, its note)."""
    pose = np.array(pose, float)
    back_off.start(0.0, tuple(pose))
    start = pose.copy()
    for i in range(200):
        step = back_off.step(i * DT, tuple(pose))
        if step.done:
            return float(np.hypot(*(pose[:2] - start[:2]))), step.note
        pose += [step.v * math.cos(pose[2]) * DT, step.v * math.sin(pose[2]) * DT, 0.0]
    raise AssertionError("the back-off never finished")


def test_back_off_leaves_an_obstacle_under_the_bumper_and_stops_at_one_behind():
    from rosshaun_navigation.move_base.recovery import BackOff

    fp = Footprint.from_polygon(footprint_from_dimensions(), 0.01)
    grid = OccupancyMap(_open(120, 120), 0.05, (0.0, 0.0, 0.0))
    costmap = Costmap(CostmapParams(), fp, grid)
    pose = (3.0, 3.0, math.pi / 2)
    front = 3.0 + max(x for x, _ in fp.polygon)       # a trunk the bumper is pressed against, marked
    # a few cm inside the footprint (the bumper bar's mark, a scan with the pose a little off)
    ring = np.linspace(0.0, 2.0 * math.pi, 24)
    costmap.mark_points(3.0 + 0.12 * np.cos(ring), front - 0.02 + 0.12 * np.sin(ring))
    costmap.update()
    assert costmap.footprint_collides([pose]).all()
    backed, note = _backing_up(costmap, pose, BackOff("back_off", costmap, 0.25, 0.08))
    assert backed == pytest.approx(0.25, abs=0.01) and "blocked" not in note

    rear = 3.0 + min(x for x, _ in fp.polygon)        # and a wall 0.15 m behind the rear
    costmap.mark_points(np.linspace(2.0, 4.0, 41), np.full(41, rear - 0.15))
    costmap.update()
    backed, note = _backing_up(costmap, pose, BackOff("back_off", costmap, 0.25, 0.08))
    assert backed < 0.15 and "the way back was blocked" in note


# --- the straight reverse leg ------------------------------------------------------------------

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
    world = World(_open())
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
    world = World(_open())
    world.pose[:] = (4.0, 2.0, 0.0)
    _wall_behind(world, 3.3)
    world.nav.set_goal(0.0, (2.5, 2.0, 0.0))
    world.run(5)
    assert any("the way back is blocked" in line for line in world.log)
    assert all(v >= 0.0 for v, _ in world.moves)   # the local planner drives forward only


def test_backing_up_stops_where_an_obstacle_appears_behind():
    world = World(_open())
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
    world = World(_open(), **params)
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


def test_a_robot_whose_estimate_strayed_deep_into_a_keepout_area_drives_out_to_its_goal():
    world = World(_open())                                   # 6 x 4 m
    # y < 1.0 m kept out (outside the lawn); the mask reaches 2 m beyond the map, as field_publisher's
    mask = OccupancyMap(np.zeros((160, 200), np.int8), 0.05, (-2.0, -2.0, 0.0))
    mask.data[:60, :] = 100
    for costmap in (world.global_costmap, world.local_costmap):
        costmap.set_keepout(mask)
        costmap.update()
    world.pose[:] = (2.0, 0.4, 0.0)                          # 0.6 m deep in it, facing along its edge
    world.nav.set_goal(0.0, (4.0, 2.5, 0.0))
    depths = []
    result = world.run(120, on_step=lambda w: depths.append(w.global_costmap.depth_at(w.pose[0], w.pose[1])[()]))
    assert result.status == GoalStatus.SUCCEEDED, result.text
    assert not any("running" in line for line in world.log), world.log   # no recovery was needed
    # it climbed out and never went back in
    assert max(depths) <= 0.65 and np.all(np.diff(depths) <= 0.05 + 1e-9)
    out = next(i for i, d in enumerate(depths) if d == 0.0)
    assert max(depths[out:]) == 0.0
