"""Drive physics: ideal kinematics without noise, realistic errors with it, collisions, bumper."""
import math

import numpy as np
import pytest

from rosshaun_description.dimensions import load_dimensions
from rosshaun_sim.robot import RobotNoise, integrate_steps
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, parse_world

DIMS = load_dimensions()
EMPTY = parse_world({"name": "empty"}, "mem")
WALL = parse_world({"name": "wall", "obstacles": [
    {"name": "wall", "type": "wall", "points": [[3, -5], [3, 5]]},
    {"name": "kerb", "type": "border_stone", "height": 0.06, "points": [[-5, -3], [5, -3]]},
    {"name": "lip", "type": "border_stone", "height": 0.02, "points": [[-5, 3], [5, 3]]},
]}, "mem")


def ideal(world=EMPTY, start=Pose2D(0, 0, 0), **kw):
    return Simulation(world, DIMS, SimConfig(robot_noise=RobotNoise.none(), **kw), seed=1, start=start)


def test_straight_drive_matches_kinematics_without_noise():
    sim = ideal()
    sim.set_wheel_speeds(2.0, 2.0)
    sim.run_for(5.0)
    expected = 2.0 * DIMS.drive.wheel_radius * 5.0
    assert sim.robot.pose.x == pytest.approx(expected, abs=1e-9)
    assert sim.robot.pose.y == pytest.approx(0.0, abs=1e-9)
    assert sim.robot.pose.yaw == pytest.approx(0.0, abs=1e-12)
    assert sim.robot.issued_steps[0] == pytest.approx(2.0 * 5.0 * DIMS.drive.steps_per_wheel_rev / (2 * math.pi))


def test_turn_in_place_matches_kinematics_without_noise():
    sim = ideal()
    sim.set_wheel_speeds(-1.0, 1.0)
    sim.run_for(2.0)
    yaw_rate = 2.0 * DIMS.drive.wheel_radius / DIMS.drive.wheel_separation
    assert sim.robot.pose.yaw == pytest.approx(yaw_rate * 2.0, abs=1e-9)
    assert math.hypot(sim.robot.pose.x, sim.robot.pose.y) < 1e-9


def test_arc_matches_kinematics_without_noise():
    sim = ideal()
    sim.set_wheel_speeds(1.0, 2.0)
    sim.run_for(3.0)
    r = DIMS.drive.wheel_radius
    v, w = 1.5 * r, r / DIMS.drive.wheel_separation
    th = w * 3.0
    assert sim.robot.pose.x == pytest.approx(v / w * math.sin(th), abs=1e-9)
    assert sim.robot.pose.y == pytest.approx(v / w * (1 - math.cos(th)), abs=1e-9)


def odometry_error(wheel_speeds, seconds, seed, wetness=0.0):
    """Position and heading error of dead reckoning from issued steps after a manoeuvre."""
    sim = Simulation(EMPTY, DIMS, SimConfig(wetness=wetness), seed=seed)
    sim.set_wheel_speeds(*wheel_speeds)
    sim.run_for(seconds)
    odo = integrate_steps(Pose2D(0, 0, 0), *sim.robot.issued_steps, DIMS)
    p = sim.robot.pose
    dyaw = math.atan2(math.sin(p.yaw - odo.yaw), math.cos(p.yaw - odo.yaw))
    return math.hypot(p.x - odo.x, p.y - odo.y), abs(dyaw)


def test_with_noise_heading_error_in_turns_exceeds_that_on_straights():
    # same wheel travel: 20 s at 2 rad/s, straight versus turning in place
    straight = np.mean([odometry_error((2.0, 2.0), 20.0, s)[1] for s in range(5)])
    turning = np.mean([odometry_error((-2.0, 2.0), 20.0, s)[1] for s in range(5)])
    assert turning > 3 * straight
    assert straight > 0.0


def test_wet_grass_slips_more():
    dry = np.mean([odometry_error((-2.0, 2.0), 20.0, s)[1] for s in range(5)])
    wet = np.mean([odometry_error((-2.0, 2.0), 20.0, s, wetness=1.0)[1] for s in range(5)])
    assert wet > 1.5 * dry


def test_hard_acceleration_loses_steps():
    sim = Simulation(EMPTY, DIMS, SimConfig(robot_noise=RobotNoise(max_wheel_accel=5.0, slip_dry=0, slip_noise=0,
                                                                    radius_error=(0, 0))), seed=1)
    sim.set_wheel_speeds(4.0, 4.0)  # from standstill: 4 rad/s at once
    sim.run_for(2.0)
    # the wheels need 0.8 s to reach speed: 0.5 * 4 rad/s * 0.8 s of rotation never happens
    lost = 0.5 * 4.0 * 0.8 * DIMS.drive.steps_per_wheel_rev / (2 * math.pi)
    assert sim.robot.lost_steps[0] == pytest.approx(lost, rel=0.02)
    assert sim.robot.pose.x == pytest.approx((4.0 * 2.0 - 1.6) * DIMS.drive.wheel_radius, rel=0.01)


def test_wheel_radii_differ_when_drawn():
    sim = Simulation(EMPTY, DIMS, SimConfig(), seed=4)
    assert sim.robot.wheel_radius[0] != sim.robot.wheel_radius[1]
    assert np.all(np.abs(np.array(sim.robot.wheel_radius) / DIMS.drive.wheel_radius - 1) < 0.01)


def test_the_robot_stops_at_a_wall_and_the_bumper_closes():
    sim = ideal(WALL)
    sim.set_wheel_speeds(3.0, 3.0)
    sim.run_for(10.0)
    front = sim.robot.pose.x + DIMS.bumper.x
    assert front == pytest.approx(3.0, abs=0.003)
    assert sim.robot.bumper_closed and sim.robot.blocked
    sim.set_wheel_speeds(-2.0, -2.0)  # back off: the bumper opens
    sim.run_for(1.0)
    assert not sim.robot.bumper_closed


def test_low_kerb_blocks_without_closing_the_bumper_and_a_lip_is_driven_over():
    sim = ideal(WALL, start=Pose2D(0, 0, -math.pi / 2))
    sim.set_wheel_speeds(3.0, 3.0)
    sim.run_for(10.0)
    assert sim.robot.pose.y == pytest.approx(-3.0 + DIMS.bumper.x, abs=0.003)
    assert sim.robot.blocked and not sim.robot.bumper_closed  # 6 cm: under the 8 cm bumper
    sim = ideal(WALL, start=Pose2D(0, 0, math.pi / 2))
    sim.set_wheel_speeds(3.0, 3.0)
    sim.run_for(15.0)
    assert sim.robot.pose.y > 3.5  # 2 cm: climbed


def test_start_inside_an_obstacle_is_rejected():
    with pytest.raises(ValueError, match="start_pose"):
        ideal(WALL, start=Pose2D(2.8, 0, 0))


def test_runs_are_reproducible_with_a_seed():
    a, b = (Simulation(EMPTY, DIMS, SimConfig(), seed=9) for _ in range(2))
    for sim in (a, b):
        sim.set_wheel_speeds(1.0, 2.5)
        sim.run_for(3.0)
    assert a.robot.pose == b.robot.pose


def test_compiled_and_numpy_box_tests_agree():
    from rosshaun_sim.robot import _box_loops, box_overlaps_numpy
    from rosshaun_sim.world import load_world

    g = load_world("garden_default").geometry.taller_than(0.03)
    rng = np.random.default_rng(2)
    hits = 0
    for _ in range(2000):
        pose = Pose2D(rng.uniform(-1, 16), rng.uniform(-1, 13), rng.uniform(-math.pi, math.pi))
        a = box_overlaps_numpy(g, pose, -0.21, 0.43, -0.235, 0.235)
        b = _box_loops(g.seg_a, g.seg_b, g.circ_center, g.circ_radius, pose.x, pose.y, pose.yaw,
                       -0.21, 0.43, -0.235, 0.235)
        assert a == b
        hits += a
    assert 50 < hits < 1950
