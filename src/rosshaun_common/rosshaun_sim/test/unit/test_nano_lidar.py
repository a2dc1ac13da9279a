"""The emulated Nano: firmware timing and behaviour, the shared wire protocol, and the driver on it."""
import math

import numpy as np
import pytest

from rosshaun_sim.devices.nano_lidar import NanoLidar, NanoLidarConfig
from three_sd_lidar.config import DriverConfig
from three_sd_lidar.driver import Driver
from three_sd_lidar.protocol import REQUEST, FrameDecoder
from rosshaun_description.dimensions import load_dimensions

STEP = math.radians(0.46875)


class RoundRoom:
    """A round room of radius 3 m around the turret; records when each reading was taken."""

    def __init__(self, radius=3.0):
        self.radius = radius
        self.ir_calls = []

    def ir_ranges(self, times, bearings):
        self.ir_calls += list(zip(times, bearings))
        return np.full(len(times), self.radius)

    def us_ranges(self, times, bearings):
        return np.full(len(times), self.radius if self.radius < 1.5 else 0.0)


def poll(nano, start, end, period=0.02, decoder=None):
    """The host's loop: ask every ``period``; yields (time, frame)."""
    decoder = decoder or FrameDecoder()
    t = start
    while t < end:
        for frame in decoder.feed(nano.receive(REQUEST, t)):
            yield t, frame
        t += period


def test_sweep_geometry_and_timing():
    physics = RoundRoom()
    nano = NanoLidar(physics, NanoLidarConfig(sweep_period=2.0))
    assert nano.config.max_position == 469
    assert nano.config.step_angle == pytest.approx(STEP, rel=1e-4)
    frames = list(poll(nano, 0.0, 9.0))
    ends = [t for t, f in frames if f.ends_sweep]
    assert len(ends) >= 3
    assert np.diff(ends) == pytest.approx(2.0, abs=0.03)
    # Each reading is taken at its own step time, one step apart within a sweep.
    times = np.array([t for t, _ in physics.ir_calls[:470]])
    assert np.diff(times) == pytest.approx(nano.config.step_period)
    bearings = np.array([b for _, b in physics.ir_calls[:470]])
    assert bearings[0] == pytest.approx(nano.config.sweep_min) and np.diff(bearings) == pytest.approx(STEP, rel=1e-4)


def test_frames_hold_consecutive_steps_and_a_slow_host_loses_only_overwritten_entries():
    nano = NanoLidar(RoundRoom(), NanoLidarConfig())
    driver = Driver(DriverConfig.from_params(lambda n, d: False if n == "partial_sectors" else d))
    # Asking every 0.1 s: 29 steps happen in between, more than one 8-entry frame carries, so
    # the 64-entry ring fills and overwrites its oldest entries.
    raw = []
    for t, frame in poll(nano, 0.0, 6.0, period=0.1):
        assert len(frame.entries) <= 8
        raw += [o.scan for o in driver.add_frame(frame, t) if o.topic == "raw_laser_scan"]
    assert raw and driver.stats.missing_steps > 0
    for scan in raw:  # what did arrive sits on the right rays
        assert np.all((scan.ranges == 0) | (np.abs(scan.ranges - 3.0) < 1e-9))


def test_the_driver_on_the_emulated_nano_sees_the_room():
    room = RoundRoom(radius=1.2)  # within reach of the ultrasonic sensors too
    nano = NanoLidar(room, NanoLidarConfig())
    driver = Driver(DriverConfig.defaults())
    scans = []
    for t, frame in poll(nano, 0.0, 4.5, period=0.01):
        scans += [o.scan for o in driver.add_frame(frame, t) if o.topic == "scan"]
    assert len(scans) == 2
    scan = scans[0]
    assert len(scan.ranges) == 470
    assert scan.ranges == pytest.approx(1.2, abs=1e-3)
    assert driver.stats.missing_steps == 0 and driver.stats.incomplete_sweeps == 0
    # The stamp is the first ray's time.
    first_ray = room.ir_calls[0][0]
    assert scan.stamp == pytest.approx(first_ray, abs=0.011)


def test_it_sleeps_when_the_host_stops_asking_and_wakes_on_a_request():
    room = RoundRoom()
    nano = NanoLidar(room, NanoLidarConfig(connection_timeout=1.0))
    list(poll(nano, 0.0, 0.9))
    nano.advance(3.0)
    assert nano.sleeping
    calls = len(room.ir_calls)
    nano.advance(10.0)
    assert len(room.ir_calls) == calls      # asleep: the turret stands still
    decoder = FrameDecoder()
    assert decoder.feed(nano.receive(REQUEST, 10.0))[0].entries == ()
    assert not nano.sleeping
    frames = [f for _, f in poll(nano, 10.02, 13.0, decoder=decoder)]
    assert any(f.ends_sweep for f in frames)


def test_requests_split_across_writes_and_garbage_are_handled():
    nano = NanoLidar(RoundRoom(), NanoLidarConfig())
    decoder = FrameDecoder()
    nano.advance(1.0)
    assert nano.receive(b"\x00\xa5", 1.0) == b""
    out = nano.receive(b"\x52", 1.0)
    frames = decoder.feed(out)
    assert len(frames) == 1 and len(frames[0].entries) == 8


def test_bad_config_is_rejected():
    with pytest.raises(ValueError):
        NanoLidar(RoundRoom(), NanoLidarConfig(entries_per_frame=41))


# --- on the simulator ----------------------------------------------------------------------

from rosshaun_sim.devices.nano_lidar import scan_world, tall_geometry  # noqa: E402
from rosshaun_sim.raycast import cast_rays  # noqa: E402
from three_sd_lidar.evaluation import distance_to_geometry, scan_points  # noqa: E402


def test_scans_in_the_house_match_the_true_ranges_within_3_percent():
    run = scan_world("house_ground_floor", 6.5)
    sim, true_pose = run.sim, run.true_pose
    assert len(run.scans["default"]) >= 2
    stamps = [s.stamp for s in run.scans["default"]]
    assert np.diff(stamps) == pytest.approx(2.0, abs=0.05)
    errors = []
    for scan in run.scans["default"]:
        x, y, yaw = true_pose(scan.stamp)
        truth = cast_rays(sim.world.geometry, (x, y), yaw + scan.angles, 10.0,
                          sim.dims.turret.height_above_ground).ranges
        ok = (scan.ranges > 0) & (truth >= 1.0) & (truth <= 4.8)
        errors.append(np.abs(scan.ranges[ok] - truth[ok]) / truth[ok])
    errors = np.concatenate(errors)
    assert len(errors) > 200
    assert np.median(errors) < 0.03


def test_motion_compensation_cuts_the_smear_of_a_turn_in_place_threefold():
    omega = 0.5
    dims = load_dimensions()
    wheel = omega * dims.drive.wheel_separation / 2.0 / dims.drive.wheel_radius
    configs = {on: DriverConfig.from_params(lambda n, d: on if n == "motion_compensation" else d)
               for on in (False, True)}
    run = scan_world("house_ground_floor", 6.5, (-wheel, wheel), configs)
    geometry = tall_geometry(run.sim)
    deviation = {}
    for on in configs:
        per_scan = [np.median(distance_to_geometry(scan_points(s, run.true_pose(s.stamp)), *geometry))
                    for s in run.scans[on][1:]]  # the first scan starts while the robot speeds up
        deviation[on] = float(np.mean(per_scan))
    assert deviation[False] > 3.0 * deviation[True], deviation


def test_device_on_the_simulators_device_layer():
    from rosshaun_sim.devices import MemoryPort, available_devices, create_device
    from rosshaun_sim.simulation import Simulation
    from rosshaun_sim.world import load_world
    assert "nano_lidar" in available_devices()
    sim = Simulation(load_world("small_lawn"), seed=1)
    device = create_device("nano_lidar", sim, sweep_period=2.0)
    port = MemoryPort()
    device.attach(port)
    sim.add_device(device)
    decoder = FrameDecoder()
    frames = []
    for _ in range(300):  # 3 s of sim time, a request every 20 ms
        if round(sim.time * 100) % 2 == 0:
            port.host_write(REQUEST)
        sim.step()
        frames += decoder.feed(port.host_read())
    assert decoder.stats.dropped == 0 and any(f.ends_sweep for f in frames)
    steps = [f.first_position + k for f in frames if f.sweep == frames[-1].sweep - 1 for k in range(len(f.entries))]
    assert steps == list(range(470))
    with pytest.raises(ValueError, match="nano_lidar"):
        create_device("nano_lidar", sim, sweep_periode=2.0)
