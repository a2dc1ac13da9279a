"""Razor AHRS text output: parsing, REP 103 conversion, calibration, resync on garbage."""
import math

import numpy as np
import pytest

from rosshaun_hw_iface.razor import ParameterError, RazorParams, RazorParser, format_line


def parser(**overrides):
    return RazorParser(RazorParams.from_params(lambda name, default: overrides.get(name, default)))


def yaw_of(q):
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def test_flat_and_still_reads_gravity_up_in_imu_link():
    [s] = parser().feed(b"#YPRAG=0.00,0.00,0.00,0.00,0.00,-256.00,0.0000,0.0000,0.0000\r\n")
    assert s.linear_acceleration == pytest.approx((0.0, 0.0, 9.806))
    assert s.orientation == pytest.approx((0.0, 0.0, 0.0, 1.0))


def test_board_yaw_clockwise_is_ros_yaw_counter_clockwise():
    # The board turns right (clockwise seen from above): its yaw grows, its z-down gyro is positive.
    [s] = parser().feed(b"#YPRAG=30.0,0,0,0,0,-256,0,0,0.25\r\n")
    assert s.yaw == pytest.approx(math.radians(-30.0))
    assert yaw_of(s.orientation) == pytest.approx(math.radians(-30.0))
    assert s.angular_velocity[2] == pytest.approx(-0.25)


def test_calibration_parameters_apply():
    p = parser(yaw_calibration=90.0, gyro_offset=[0.0, 0.0, 0.01], accel_factor=0.05)
    [s] = p.feed(b"#YPRAG=0,0,0,10,0,-200,0,0,-0.11\r\n")
    assert s.yaw == pytest.approx(math.pi / 2)
    assert s.angular_velocity[2] == pytest.approx(0.10)
    assert s.linear_acceleration == pytest.approx((0.5, 0.0, 10.0))


def test_lines_split_across_reads_are_joined():
    p = parser()
    line = format_line(12.5, 1.0, -2.0, (0, 0, -256), (0.0, 0.0, 0.1))
    assert p.feed(line[:7]) == []
    assert p.feed(line[7:20]) == []
    [s] = p.feed(line[20:])
    assert s.yaw == pytest.approx(math.radians(-12.5))
    assert p.garbled == 0


@pytest.mark.parametrize("junk", [
    b"#YPRAG=1,2,3\r\n",                  # too few fields
    b"#YPRAG=1,2,3,4,5,6,7,8,x\r\n",      # not a number
    b"#YPRAG=1,2,3,4,5,6,7,8,nan\r\n",    # not finite
    b"\x00\xff\xfe garbage\r\n",         # line noise
    b"#YPR=1,2,3\r\n",                    # another output mode
])
def test_garbled_lines_are_counted_and_skipped(junk):
    p = parser()
    good = format_line(5.0, 0, 0, (0, 0, -256), (0, 0, 0))
    samples = p.feed(good + junk + good)
    assert len(samples) == 2
    assert p.garbled == 1 and p.samples == 2


def test_resync_on_a_header_after_junk():
    p = parser()
    samples = p.feed(b"\x13#YPR" + format_line(5.0, 0, 0, (0, 0, -256), (0, 0, 0)))
    assert len(samples) == 1 and p.garbled == 1


def test_endless_junk_without_newline_is_dropped_and_parsing_recovers():
    p = parser()
    assert p.feed(b"x" * 1000) == []
    assert p.garbled >= 1
    assert len(p.feed(b"\n" + format_line(1.0, 0, 0, (0, 0, -256), (0, 0, 0)))) == 1


def test_random_bytes_never_raise():
    rng = np.random.default_rng(7)
    p = parser()
    good = format_line(1.0, 2.0, 3.0, (1, 2, -256), (0.01, 0.02, 0.03))
    for _ in range(200):
        p.feed(rng.integers(0, 256, int(rng.integers(0, 80))).astype(np.uint8).tobytes())
        p.feed(b"\n" + good)
    assert p.samples >= 190


def test_format_line_round_trips_through_the_parser():
    [s] = parser().feed(format_line(-45.0, 10.0, 5.0, (12, -3, -250), (0.1, -0.2, 0.3)))
    assert s.angular_velocity == pytest.approx((0.1, 0.2, -0.3))
    assert s.linear_acceleration == pytest.approx((12 * 9.806 / 256, 3 * 9.806 / 256, 250 * 9.806 / 256))


@pytest.mark.parametrize("name, value", [("baud", 0), ("accel_factor", -1.0), ("gyro_offset", [0, 0]),
                                         ("orientation_covariance", [-1, 0, 0]), ("frame_id", "")])
def test_bad_parameters_are_named(name, value):
    with pytest.raises(ParameterError, match=f"~{name}"):
        RazorParams.from_params(lambda n, d: value if n == name else d)
