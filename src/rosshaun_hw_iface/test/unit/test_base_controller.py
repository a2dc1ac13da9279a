"""cmd_vel -> wheel speeds with limits, and step counts -> odometry."""
import math

import pytest

from rosshaun_description.dimensions import load_dimensions
from rosshaun_hw_iface.base_controller import (BaseControllerParams, ParameterError, StepOdometry, WheelCommander,
                                               body_to_wheels, covariance_matrix, step_delta)

DIMS = load_dimensions()


def params(**overrides):
    return BaseControllerParams.from_params(lambda name, default: overrides.get(name, default), DIMS)


def test_defaults_come_from_the_robot_dimensions():
    p = params()
    assert p.wheel_radius == DIMS.drive.wheel_radius
    assert p.wheel_separation == DIMS.drive.wheel_separation
    assert p.steps_per_wheel_rev == DIMS.drive.steps_per_wheel_rev
    assert p.metres_per_step == pytest.approx(DIMS.drive.metres_per_step)


@pytest.mark.parametrize("name, value, message", [
    ("wheel_radius", 0.0, "~wheel_radius: must be a number > 0"),
    ("linear/x/max_velocity", -1.0, "~linear/x/max_velocity: must be >= 0"),
    ("linear/x/min_acceleration", 0.5, "~linear/x/min_acceleration: must be <= 0"),
    ("pose_covariance_diagonal", [1, 2, 3], "~pose_covariance_diagonal: must be a list of 6"),
    ("cmd_vel_timeout", "soon", "~cmd_vel_timeout"),
    ("odom_frame_id", "", "~odom_frame_id"),
])
def test_bad_parameters_are_named(name, value, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(")):
        params(**{name: value})


def test_straight_and_turn_in_place_wheel_speeds():
    p = params()
    left, right = body_to_wheels(0.195, 0.0, p)
    assert left == pytest.approx(2.0) and right == pytest.approx(2.0)
    # Turning in place at 1 rad/s: each wheel's contact point moves 0.21 m/s.
    left, right = body_to_wheels(0.0, 1.0, p)
    assert right == pytest.approx(0.21 / 0.0975) and left == pytest.approx(-0.21 / 0.0975)


def test_wheel_speed_limit_scales_both_wheels_and_keeps_the_curvature():
    p = params()
    left, right = body_to_wheels(1.0, 1.0, p)
    assert max(abs(left), abs(right)) == pytest.approx(DIMS.drive.max_wheel_speed)
    unlimited = ((1.0 - 0.21) / 0.0975, (1.0 + 0.21) / 0.0975)
    assert left / right == pytest.approx(unlimited[0] / unlimited[1])


def test_acceleration_limit_ramps_the_speed():
    p = params()
    cmd = WheelCommander(p)
    cmd.command(0.4, 0.0, 0.0)
    cmd.update(0.0)
    speeds = []
    for i in range(1, 11):
        cmd.command(0.4, 0.0, i * 0.1)
        cmd.update(i * 0.1)
        speeds.append(cmd.body_velocity[0])
    assert speeds[0] == pytest.approx(0.05)  # 0.5 m/s^2 for 0.1 s
    assert speeds[-1] == pytest.approx(0.4)  # and held at the speed limit
    assert all(b >= a for a, b in zip(speeds, speeds[1:]))


def test_velocity_limits_clip_commands():
    cmd = WheelCommander(params(**{"linear/x/has_acceleration_limits": False,
                                   "angular/z/has_acceleration_limits": False}))
    cmd.command(2.0, -5.0, 0.0)
    cmd.update(0.0)
    assert cmd.body_velocity == (0.4, -1.5)


def test_command_timeout_brakes_to_zero():
    cmd = WheelCommander(params(**{"linear/x/has_acceleration_limits": False}))
    cmd.command(0.3, 0.0, 0.0)
    assert cmd.update(0.4)[0] > 0
    assert cmd.update(0.6) == (0.0, 0.0)


def test_nan_command_is_ignored():
    cmd = WheelCommander(params(**{"linear/x/has_acceleration_limits": False}))
    cmd.command(0.2, 0.0, 0.0)
    cmd.command(float("nan"), 0.0, 0.1)
    left, _ = cmd.update(0.1)
    assert left == pytest.approx(0.2 / DIMS.drive.wheel_radius)


def test_step_delta_across_the_int32_wrap():
    assert step_delta(5, 3) == 2
    assert step_delta(-2 ** 31, 2 ** 31 - 1) == 1
    assert step_delta(2 ** 31 - 1, -2 ** 31) == -1


def test_odometry_of_a_straight_line_and_a_turn_in_place():
    p = params()
    odom = StepOdometry(p)
    odom.update(0, 0, 0.0)
    steps = int(DIMS.drive.steps_per_wheel_rev)  # one wheel revolution
    state = odom.update(steps, steps, 2.0)
    assert state.x == pytest.approx(2 * math.pi * 0.0975) and state.y == pytest.approx(0.0, abs=1e-12)
    assert state.linear == pytest.approx(math.pi * 0.0975)
    # A quarter turn in place: each wheel rolls (pi/2) * sep/2.
    quarter = round((math.pi / 2) * 0.21 / p.metres_per_step)
    state = odom.update(steps - quarter, steps + quarter, 3.0)
    assert state.yaw == pytest.approx(math.pi / 2, abs=1e-3)
    assert state.x == pytest.approx(2 * math.pi * 0.0975)
    assert state.angular == pytest.approx(math.pi / 2, abs=1e-3)


def test_odometry_of_a_full_circle_returns_to_the_start():
    p = params()
    odom = StepOdometry(p)
    odom.update(0, 0, 0.0)
    # Radius 1 m circle: left wheel on r - sep/2, right on r + sep/2, in 100 updates.
    left_total = 2 * math.pi * (1.0 - 0.21) / p.metres_per_step
    right_total = 2 * math.pi * (1.0 + 0.21) / p.metres_per_step
    for i in range(1, 101):
        state = odom.update(round(left_total * i / 100), round(right_total * i / 100), i * 0.1)
    assert math.hypot(state.x, state.y) < 0.01
    assert abs(state.yaw) < 1e-3


def _turning_counts(p, rate, period, n):
    """Step counts of a turn in place at ``rate`` rad/s sampled every ``period`` s."""
    per_second = rate * 0.21 / p.metres_per_step
    return [(-round(per_second * period * i), round(per_second * period * i)) for i in range(n)]


def test_odometry_velocity_survives_a_clock_step_between_two_counts():
    # rosserial's time sync sets the Mega's clock back 40 ms (then forward 30 ms) in a turn at
    # 0.8 rad/s sampled every 50 ms: the stamps jump, the counts do not
    p = params()
    odom = StepOdometry(p)
    stamps = [0.05 * i for i in range(40)]
    stamps[20:] = [t - 0.04 for t in stamps[20:]]
    stamps[30:] = [t + 0.03 for t in stamps[30:]]
    for (left, right), stamp in zip(_turning_counts(p, 0.8, 0.05, 40), stamps):
        state = odom.update(left, right, stamp)
        assert state.angular == pytest.approx(0.8, rel=0.05) or stamp == 0.0   # (whole steps)


def test_odometry_velocity_over_a_dropped_frame_is_the_mean_over_both_periods():
    p = params()
    odom = StepOdometry(p)
    counts = _turning_counts(p, 0.5, 0.05, 20)
    for i, ((left, right), stamp) in enumerate(zip(counts, [0.05 * i for i in range(20)])):
        if i == 12:
            continue                                  # this frame never arrived
        state = odom.update(left, right, stamp)
        assert state.angular == pytest.approx(0.5, rel=0.05) or i == 0


def test_covariance_matrix_diagonal():
    m = covariance_matrix([1, 2, 3, 4, 5, 6])
    assert [m[7 * i] for i in range(6)] == [1, 2, 3, 4, 5, 6]
    assert sum(m) == 21
