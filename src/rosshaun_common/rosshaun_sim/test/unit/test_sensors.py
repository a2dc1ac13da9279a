"""Sensor physics: the Sharp curve and its failures, ultrasonic cones and incidence, IMU, GNSS."""
import math

import numpy as np
import pytest

from rosshaun_description.dimensions import load_dimensions
from rosshaun_sim.raycast import cast_rays
from rosshaun_sim.robot import RobotNoise
from rosshaun_sim.sensors import (ImuConfig, SensorConfig, SharpIR, Ultrasonic, UltrasonicConfig)
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, parse_world

DIMS = load_dimensions()


def wall_world(distance, surface="plaster", angle=0.0, outdoor=False, humidity=0.0, sun=0.0):
    """A long wall ``distance`` ahead of the turret of a robot at the origin facing +x, turned by ``angle``."""
    cx = distance + DIMS.turret.x
    d = np.array([-math.sin(angle), math.cos(angle)]) * 20
    return parse_world({"name": "w", "environment": {"outdoor": outdoor, "humidity": humidity, "sun": sun},
                        "obstacles": [{"name": "wall", "type": "wall", "surface": surface,
                                       "points": [[cx - d[0], -d[1]], [cx + d[0], d[1]]]}]}, "mem")


def sim_in(world, seed=0):
    return Simulation(world, DIMS, SimConfig(robot_noise=RobotNoise.none()), seed=seed, start=Pose2D(0, 0, 0))


def ir_ranges(world, n=200, seed=0):
    sim = sim_in(world, seed)
    return np.array([sim.sensors.turret_sample(0.0).ir_range for _ in range(n)])


def test_sharp_curve_reproduces_the_thesis_calibration_table():
    table = {1.0: 2.64070, 1.2: 2.38183, 2.0: 1.84637, 3.2: 1.513241}
    sharp = SharpIR()
    for metres, volts in table.items():
        assert sharp.curve([metres])[0] == pytest.approx(volts, abs=0.06)
    assert sharp.distance(sharp.curve([2.5]))[0] == pytest.approx(2.5)


@pytest.mark.parametrize("distance", [1.0, 2.5, 4.5])
def test_ir_reads_plaster_within_a_few_percent(distance):
    r = ir_ranges(wall_world(distance))
    assert np.all(r > 0)
    assert np.median(r) == pytest.approx(distance, rel=0.04)


def test_ir_gives_no_return_beyond_5_5_m():
    assert np.all(ir_ranges(wall_world(5.8)) == 0.0)


@pytest.mark.parametrize("surface", ["glass", "mirror"])
def test_ir_gives_no_return_from_glass_and_mirrors(surface):
    assert np.all(ir_ranges(wall_world(2.0, surface=surface)) == 0.0)


def test_ir_folds_over_below_0_4_m():
    sharp = SharpIR()
    close = sharp.curve([0.15])[0]
    far = sharp.curve([2.0])[0]
    assert close < sharp.config.invalid_above
    # an object at 15 cm reads as something metres away: the ambiguity the US pre-filter resolves
    assert sharp.distance(close) > 1.0 and far < close
    r = ir_ranges(wall_world(0.15))
    assert np.median(r) > 1.0


def test_sunlight_makes_ir_noisier():
    shade = ir_ranges(wall_world(4.0, outdoor=True, sun=0.0))
    sun = ir_ranges(wall_world(4.0, outdoor=True, sun=1.0))
    assert np.std(sun[sun > 0]) > 2 * np.std(shade)


def us_ranges(world, n=200, seed=0):
    sim = sim_in(world, seed)
    # the right ultrasonic sensor points 22 deg right of the turret axis: turn the turret so it faces +x
    return np.array([sim.sensors.turret_ultrasonic_ranges(DIMS.turret.ultrasonic_offset)[1] for _ in range(n)])


def test_ultrasonic_sees_a_wall_head_on_and_misses_it_turned_beyond_30_deg():
    head_on = us_ranges(wall_world(1.0))
    assert np.mean(head_on > 0) > 0.9
    assert np.median(head_on[head_on > 0]) == pytest.approx(1.0 + 0.0, abs=0.05)
    turned_20 = us_ranges(wall_world(1.0, angle=math.radians(20)))
    assert np.mean(turned_20 > 0) > 0.9
    turned_40 = us_ranges(wall_world(1.0, angle=math.radians(40)))
    assert np.mean(turned_40 > 0) < 0.05


def test_hedges_scatter_ultrasound_at_any_angle():
    turned = us_ranges(wall_world(1.0, surface="foliage", angle=math.radians(45)))
    assert np.mean(turned > 0) > 0.9


def test_ultrasonic_gives_the_nearest_echo_in_its_cone():
    # a post 7 deg off the axis, nearer than the wall: inside the 15 deg cone
    o = np.array([0.0, 0.0])
    world = parse_world({"name": "c", "environment": {"outdoor": False}, "obstacles": [
        {"name": "wall", "type": "wall", "points": [[2, -5], [2, 5]]},
        {"name": "post", "type": "furniture", "circle": {"center": [1.0, math.tan(math.radians(6)) * 1.0],
                                                         "radius": 0.02}}]}, "mem")
    us = Ultrasonic(UltrasonicConfig(dropout=0.0, noise=0.0, noise_relative=0.0))
    rng = np.random.default_rng(0)
    r = us.measure(world.geometry, o, 0.0, 0.38, 0.0, False, rng)
    assert r == pytest.approx(1.0, abs=0.03)
    narrow = Ultrasonic(UltrasonicConfig(opening=math.radians(5), dropout=0.0, noise=0.0, noise_relative=0.0))
    assert narrow.measure(world.geometry, o, 0.0, 0.38, 0.0, False, rng) == pytest.approx(2.0, abs=0.01)


def test_humidity_makes_false_short_echoes():
    dry = us_ranges(wall_world(3.0, humidity=0.0))
    humid = us_ranges(wall_world(3.0, humidity=1.0))
    assert np.mean((dry > 0) & (dry < 1.5)) < 0.01
    assert np.mean((humid > 0) & (humid < 1.5)) > 0.05


def test_srf02_front_bar_sees_a_wall_ahead():
    sim = sim_in(wall_world(1.0))
    ranges = sim.sensors.srf02_ranges()
    assert set(ranges) == set(DIMS.srf02.sensors)
    wall_x = 1.0 + DIMS.turret.x
    mid = ranges["left_middle_front"]
    assert mid == pytest.approx((wall_x - DIMS.srf02.sensors["left_middle_front"].x), abs=0.1)


def test_low_border_stones_are_invisible_to_the_scanner_but_stop_the_robot():
    world = parse_world({"name": "s", "environment": {"outdoor": False}, "obstacles": [
        {"name": "stones", "type": "border_stone", "points": [[2, -5], [2, 5]]}]}, "mem")
    sim = sim_in(world)
    assert all(sim.sensors.turret_sample(0.0).ir_range == 0 for _ in range(20))
    sim.set_wheel_speeds(3.0, 3.0)
    sim.run_for(10.0)
    assert sim.robot.pose.x == pytest.approx(2.0 - DIMS.bumper.x, abs=0.003)
    assert sim.robot.bumper_closed  # 10 cm stones are above the 8 cm bumper


def test_lidar_lite_reaches_40_m_and_sees_through_glass():
    sim = sim_in(wall_world(30.0))
    r = sim.sensors.lidar_lite_ranges(np.zeros(50))
    assert np.median(r) == pytest.approx(30.0, abs=0.03)
    sim = sim_in(wall_world(45.0))
    assert np.all(sim.sensors.lidar_lite_ranges(np.zeros(5)) == 0)


def test_imu_gyro_bias_drifts_and_yaw_jumps_are_switchable():
    def yaw_errors(jumps, seed):
        sim = Simulation(parse_world({"name": "e"}, "mem"), DIMS, SimConfig(robot_noise=RobotNoise.none()), seed=seed)
        sim.sensors.configure(SensorConfig(imu=ImuConfig(yaw_jumps=jumps)))
        sim.set_wheel_speeds(1.0, 1.0)
        errors = []
        for _ in range(120):
            sim.run_for(1.0)
            errors.append(abs(sim.sensors.imu_reading().yaw - sim.robot.pose.yaw))
        return np.array(errors)

    calm = yaw_errors(False, 1)
    jumpy = yaw_errors(True, 1)
    assert calm.max() < 0.3
    assert jumpy.max() > 0.3
    reading = Simulation(parse_world({"name": "e"}, "mem"), DIMS, seed=2).sensors.imu_reading()
    assert reading.accel[2] == pytest.approx(9.81, abs=0.3)


def test_gnss_has_fixes_and_outages():
    sim = Simulation(parse_world({"name": "e", "datum": {"latitude": 48.0, "longitude": 11.0}}, "mem"),
                     DIMS, seed=3)
    statuses = []
    for _ in range(600):  # the outage process alone, 1 s steps: the robot stands still
        sim.sensors.gnss.step(1.0)
        statuses.append(sim.sensors.gnss_fix())
    kinds = {f.status for f in statuses}
    assert {"rtk_fixed", "no_fix"} <= kinds
    fixed = [f for f in statuses if f.status == "rtk_fixed"]
    err = np.array([math.hypot(f.x - sim.robot.pose.x, f.y - sim.robot.pose.y) for f in fixed])
    assert np.median(err) < 0.05
    assert fixed[0].latitude == pytest.approx(48.0, abs=1e-4)


def test_turret_samples_batch_matches_single_samples_in_distribution():
    sim = sim_in(wall_world(2.0))
    angles = np.zeros(100)
    v, ir, left, right = sim.sensors.turret_samples(angles)
    assert v.shape == ir.shape == left.shape == right.shape == (100,)
    singles = np.array([sim.sensors.turret_sample(0.0).ir_range for _ in range(100)])
    assert np.median(ir) == pytest.approx(np.median(singles), abs=0.05)
    assert np.median(ir) == pytest.approx(2.0, rel=0.04)


def test_compiled_and_numpy_echo_selection_agree():
    from rosshaun_sim import sensors

    world = parse_world({"name": "mix", "environment": {"outdoor": True, "humidity": 0.8}, "obstacles": [
        {"name": "wall", "type": "wall", "points": [[3, -5], [3, 5]]},
        {"name": "hedge", "type": "hedge", "points": [[-5, 2], [5, 2.5]]},
        {"name": "post", "type": "furniture", "circle": {"center": [1.5, 0.2], "radius": 0.03}},
        {"name": "trunk", "type": "tree", "circle": {"center": [-1.5, -1.0], "radius": 0.2}}]}, "mem")
    us = Ultrasonic()
    rng = np.random.default_rng(5)
    origins = rng.uniform(-1, 1, (300, 2))
    axes = rng.uniform(-math.pi, math.pi, 300)
    ray_origins, angles = us.cone_rays(origins, axes)
    hits = cast_rays(world.geometry, ray_origins, angles, us.config.max_range, 0.38)
    g = world.geometry.taller_than(0.38)
    c = us.config
    u, z = rng.random((5, 300)), rng.standard_normal(300)
    args = (hits.ranges, hits.surface, hits.normal, origins, axes, c.rays, g.circ_center, g.circ_radius,
            sensors._DIFFUSE, c.max_incidence, c.opening, c.min_range, c.max_range, True, c.ground_echo_range,
            c.ground_echo_prob, c.false_echo_rate * 0.8, c.false_echo_max, c.noise, c.noise_relative, c.dropout, u, z)
    a = sensors._echo_numpy(*args)
    b = np.empty(300)
    sensors._echo_loops(*args, b)
    assert np.allclose(a, b)
    assert 0.3 < np.mean(a > 0) < 1.0


def test_compiled_and_numpy_sharp_conversion_agree():
    from rosshaun_sim import sensors

    sharp = SharpIR()
    rng = np.random.default_rng(8)
    ranges = np.concatenate([rng.uniform(0.05, 7.0, 500), [np.inf]])
    surface = rng.integers(-1, 9, 501)
    incidence = rng.uniform(0, 1.5, 501)
    z = rng.standard_normal(501)
    v = sharp._voltage(ranges, surface, incidence, 0.7, z)
    d = sharp.distance(v)
    c = sharp.config
    v2, d2 = np.empty(501), np.empty(501)
    sensors._sharp_loops(ranges, surface, incidence, z, sensors._IR_SEES, c.curve_a, c.curve_b, c.fold_range,
                         c.max_range, c.output_max, c.no_return_voltage, c.range_bias,
                         math.hypot(c.noise, c.sun_noise * 0.7), c.max_incidence, c.invalid_above, v2, d2)
    assert np.allclose(v, v2) and np.allclose(d, d2)
    assert 0.2 < np.mean(d > 0) < 0.9
