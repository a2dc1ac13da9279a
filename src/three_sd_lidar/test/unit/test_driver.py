"""The driver core: frames to sweeps, the filter stages, motion compensation, partial sectors."""
import math

import numpy as np
import pytest

from three_sd_lidar.config import PARAMETERS, ConfigError, DriverConfig, parameter_table
from three_sd_lidar.driver import Driver, reproject
from three_sd_lidar.protocol import Entry, Frame

STEP_US = 3404


def room_range(x, y, yaw, half=3.0):
    """Range from (x, y) along yaw to the walls of a square room of side 2*half at the origin."""
    c, s = math.cos(yaw), math.sin(yaw)
    hits = []
    for d, p in ((c, x), (s, y)):
        if d > 1e-12:
            hits.append((half - p) / d)
        elif d < -1e-12:
            hits.append((-half - p) / d)
    return min(hits)


def sweep_frames(config, sweep, t0, pose=lambda t: (0.0, 0.0, 0.0), per_frame=8, drop=()):
    """Frames of one sweep as the Nano sends them; yields (frame, receive_time)."""
    step = STEP_US * 1e-6
    n = config.ray_count
    entries = []
    for p in range(n):
        t = t0 + p * step
        x, y, yaw = pose(t)
        a = config.sweep_min + p * config.step_angle
        ir = room_range(x, y, yaw + a)
        entries.append((p, Entry(round(ir, 3), 0.0, 0.0), t))
    for index, start in enumerate(range(0, n, per_frame)):
        chunk = entries[start:start + per_frame]
        last_p, _, last_t = chunk[-1]
        frame = Frame(sweep, last_p, n - 1, STEP_US, 1, tuple(e for _, e, _ in chunk))
        if index not in drop:
            yield frame, last_t + 0.001


def test_config_validates_and_names_the_parameter():
    c = DriverConfig.defaults()
    assert c.ray_count == 470 and c.near_range_window_steps == 2
    assert [p.name for p in PARAMETERS] == list(DriverConfig.__dataclass_fields__)
    with pytest.raises(ConfigError, match="~weight"):
        DriverConfig.from_params(lambda name, d: 1.5 if name == "weight" else d)
    with pytest.raises(ConfigError, match="~interpolation_max_steps"):
        DriverConfig.from_params(lambda name, d: 2.5 if name == "interpolation_max_steps" else d)
    with pytest.raises(ConfigError, match="~motion_compensation"):
        DriverConfig.from_params(lambda name, d: "yes" if name == "motion_compensation" else d)
    assert "`~eps`" in parameter_table()


def test_a_still_sweep_gives_the_room_with_correct_scan_geometry():
    config = DriverConfig.from_params(lambda n, d: False if n == "partial_sectors" else d)
    driver = Driver(config)
    out = []
    for frame, t in sweep_frames(config, 1, 10.0):
        out += driver.add_frame(frame, t)
    assert [o.topic for o in out] == ["raw_laser_scan", "filter_laser_scan", "scan"]
    scan = out[-1].scan
    assert len(scan.ranges) == 470
    assert scan.angle_min == pytest.approx(config.sweep_min)
    assert scan.angle_increment == pytest.approx(config.step_angle)
    assert scan.angle_max == pytest.approx(config.sweep_min + 469 * config.step_angle)
    assert scan.stamp == pytest.approx(10.0, abs=1e-3)          # the first ray's time
    assert scan.time_increment == pytest.approx(STEP_US * 1e-6)  # no odom: not compensated
    expected = [room_range(0, 0, a) for a in scan.angles]
    assert scan.ranges == pytest.approx(expected, abs=1e-3)
    assert driver.stats.sweeps == 1 and driver.stats.missing_steps == 0


def test_a_lost_frame_costs_its_rays_only_and_short_gaps_are_interpolated():
    config = DriverConfig.from_params(lambda n, d: False if n == "partial_sectors" else d)
    driver = Driver(config)
    out = []
    frames = list(sweep_frames(config, 3, 0.0, per_frame=4, drop={10, 30, 31, 32}))
    for frame, t in frames:
        out += driver.add_frame(frame, t)
    raw, final = out[0].scan, out[2].scan
    assert np.count_nonzero(raw.ranges == 0) == 16 and driver.stats.missing_steps == 16
    # Four missing rays: chord interpolation; twelve: too long, stays empty.
    assert np.all(final.ranges[40:44] > 0) and np.count_nonzero(final.ranges == 0) == 12
    expected = np.array([room_range(0, 0, a) for a in final.angles])
    assert final.ranges[40:44] == pytest.approx(expected[40:44], rel=1e-3)


def test_sweep_ends_on_a_new_sweep_number_when_max_was_lost():
    config = DriverConfig.from_params(lambda n, d: False if n == "partial_sectors" else d)
    driver = Driver(config)
    frames = list(sweep_frames(config, 5, 0.0))
    out = []
    for frame, t in frames[:-1]:
        out += driver.add_frame(frame, t)
    assert out == []
    first_of_next = next(sweep_frames(config, 6, 2.0))
    out = driver.add_frame(*first_of_next)
    assert [o.topic for o in out] == ["raw_laser_scan", "filter_laser_scan", "scan"]
    assert driver.stats.incomplete_sweeps == 1


def turning(rate):
    return lambda t: (0.3, -0.2, rate * t)


def pose_lookup(pose):
    def lookup(times):
        poses = np.array([pose(t) for t in times])
        return poses[:, 0], poses[:, 1], poses[:, 2]
    return lookup


def scan_error(scan, pose):
    """Median distance of the scan's points, placed with the pose at its stamp, from the walls."""
    x, y, yaw = pose(scan.stamp)
    ok = scan.ranges > 0
    a = scan.angles[ok] + yaw
    px = x + scan.ranges[ok] * np.cos(a)
    py = y + scan.ranges[ok] * np.sin(a)
    return float(np.median(np.abs(np.maximum(np.abs(px), np.abs(py)) - 3.0)))


@pytest.mark.parametrize("rate", [0.5, -0.5])
def test_motion_compensation_straightens_a_scan_taken_while_turning(rate):
    errors = {}
    for compensate in (False, True):
        config = DriverConfig.from_params(
            lambda n, d: compensate if n == "motion_compensation" else False if n == "partial_sectors" else d)
        driver = Driver(config)
        out = []
        for frame, t in sweep_frames(config, 1, 0.0, pose=turning(rate)):
            out += driver.add_frame(frame, t, pose_lookup(turning(rate)))
        scan = out[-1].scan
        errors[compensate] = scan_error(scan, turning(rate))
        assert scan.time_increment == (0.0 if compensate else pytest.approx(STEP_US * 1e-6))
    assert errors[True] < 0.02 and errors[False] > 10 * errors[True]


def test_reproject_is_identity_without_motion():
    ranges = np.array([1.0, 0.0, 2.0, 3.0])
    angles = np.array([0.0, 0.1, 0.2, 0.3])
    still = (np.zeros(4), np.zeros(4), np.zeros(4))
    assert reproject(ranges, angles, still, (0, 0, 0), 0.0, 0.1, 4) == pytest.approx(ranges)


def test_partial_sectors_arrive_during_the_sweep_and_match_the_full_scan():
    config = DriverConfig.defaults()
    driver = Driver(config)
    timeline = []
    for frame, t in sweep_frames(config, 1, 0.0):
        for o in driver.add_frame(frame, t):
            timeline.append((t, o))
    sectors = [o.scan for _, o in timeline if o.topic == "scan_sector"]
    full = next(o.scan for _, o in timeline if o.topic == "scan")
    width = config.sector_steps
    assert len(sectors) == math.ceil(470 / width)
    # Contiguous, and equal to the full scan where they overlap.
    start = 0
    for s in sectors:
        first = int(round((s.angle_min - config.sweep_min) / config.step_angle))
        assert first == start
        assert s.ranges == pytest.approx(full.ranges[first:first + len(s.ranges)])
        start += len(s.ranges)
    assert start == 470
    # The first sector came long before the sweep ended.
    first_time = next(t for t, o in timeline if o.topic == "scan_sector")
    assert first_time < 0.5 * timeline[-1][0]


def test_ultrasonic_readings_take_the_side_from_the_step_parity():
    config = DriverConfig.defaults()
    driver = Driver(config)
    frame = Frame(1, 101, 469, STEP_US, 4, (Entry(2.0, 0.0, 0.0), Entry(2.0, 0.5, 0.0), Entry(2.0, 0.0, 0.7)))
    left, right = driver.ultrasonic_readings(frame)
    assert left[0] == "left" and left[2] == 0.5
    assert left[1] == pytest.approx(config.sweep_min + 100 * config.step_angle + config.ultrasonic_offset)
    assert left[3] == pytest.approx(0.004 + STEP_US * 1e-6)
    assert right[0] == "right" and right[2] == 0.7 and right[3] == pytest.approx(0.004)


def test_distance_to_geometry():
    from three_sd_lidar.evaluation import distance_to_geometry
    points = np.array([[0.5, 0.2], [2.0, 0.0], [5.0, 5.5]])
    seg_a, seg_b = np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]])
    d = distance_to_geometry(points, seg_a, seg_b, np.array([[5.0, 5.0]]), np.array([0.25]))
    assert d == pytest.approx([0.2, 1.0, 0.25])


def test_readme_parameter_table_is_the_code_one():
    import os
    readme = os.path.join(os.path.dirname(__file__), "..", "..", "README.md")
    assert parameter_table() in open(readme).read()
