"""The emulated Razor's lines, read back by the driver's parser, give the simulated IMU in REP 103."""
import math

import pytest

from rosshaun_hw_iface.razor import RazorParams, RazorParser
from rosshaun_sim.devices import MemoryPort, create_device
from rosshaun_sim.devices.razor_imu import EmulatedRazor
from rosshaun_sim.sensors import ImuConfig, SensorConfig
from rosshaun_sim.simulation import Simulation
from rosshaun_sim.world import Pose2D, load_world


def rig(garble=0.0, imu=ImuConfig(gyro_noise=0.0, gyro_bias_std=0.0, gyro_bias_walk=0.0, accel_noise=0.0)):
    sim = Simulation(load_world("small_lawn"), seed=2, start=Pose2D(2.0, 2.0, 0.5))
    sim.sensors.configure(SensorConfig(imu=imu))
    port = MemoryPort()
    razor = create_device("razor_imu", sim, garble_probability=garble)
    assert isinstance(razor, EmulatedRazor)
    razor.attach(port)
    sim.add_device(razor)
    return sim, port, razor, RazorParser(RazorParams.from_params(lambda n, d: d))


def test_a_turning_robot_reads_its_yaw_rate_and_gravity_in_imu_link():
    sim, port, razor, parser = rig()
    sim.set_wheel_speeds(-1.0, 1.0)  # turning left (counter-clockwise) in place
    sim.run_for(2.0)
    samples = parser.feed(port.host_read())
    assert len(samples) == pytest.approx(100, abs=2)  # 50 Hz
    assert parser.garbled == 0
    last = samples[-1]
    assert last.angular_velocity[2] == pytest.approx(sim.robot.omega, abs=0.02)
    assert sim.robot.omega > 0.3
    assert last.linear_acceleration[2] == pytest.approx(9.80665, abs=0.05)
    # The board's own yaw, aligned with ROS yaw (no jumps configured, no drift without bias).
    assert math.remainder(last.yaw - sim.robot.pose.yaw, 2 * math.pi) == pytest.approx(0.0, abs=0.02)


def test_stop_and_start_streaming_commands():
    sim, port, razor, _ = rig()
    port.host_write(b"#o0")
    sim.run_for(0.5)
    assert razor.lines <= 1
    port.host_write(b"#ox#o1")
    sim.run_for(0.5)
    assert razor.lines >= 20


def test_garbled_lines_are_skipped_by_the_driver_and_the_rest_parse():
    sim, port, razor, parser = rig(garble=0.2)
    sim.run_for(4.0)
    samples = parser.feed(port.host_read())
    assert parser.garbled > 5
    assert len(samples) + parser.garbled >= razor.lines - 2  # the last line may still be on the wire
    assert len(samples) > 0.6 * razor.lines
