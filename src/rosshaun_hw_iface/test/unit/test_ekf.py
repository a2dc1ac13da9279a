"""The odometry-fusion EKF: dead reckoning, gyro bias at standstill, turns, yaw jump rejection."""
import math

import numpy as np
import pytest

from rosshaun_hw_iface.ekf import EkfParams, OdomEkf, ParameterError


def ekf(**overrides):
    return OdomEkf(EkfParams.from_params(lambda name, default: overrides.get(name, default)))


def test_odometry_alone_dead_reckons_a_straight_line():
    f = ekf()
    for i in range(101):
        f.update_odometry(0.3, 0.0, i * 0.05)
    assert f.x == pytest.approx(1.5, rel=0.01)
    assert abs(f.y) < 1e-9 and abs(f.yaw) < 1e-9


def test_gyro_bias_is_learnt_while_standing_still():
    f = ekf()
    rng = np.random.default_rng(3)
    t = 0.0
    for _ in range(30 * 50):  # 30 s at 50 Hz, odometry at 25 Hz
        t += 0.02
        f.update_gyro(0.012 + rng.normal(0, 0.003), t)
        if round(t / 0.02) % 2 == 0:
            f.update_odometry(0.0, 0.0, t)
    assert f.state[5] == pytest.approx(0.012, abs=0.001)
    assert abs(f.yaw) < math.radians(0.5)


def test_in_turns_the_heading_follows_the_gyro_rather_than_the_scrubbing_wheels():
    """10 s standing (the gyro bias, zero, is learnt), then 10 s turning at 0.95 rad/s (spun up in
    0.3 s) while the wheels claim 5.3 % more. Gyro at 50 Hz, odometry at 16.7 Hz between the gyro's
    samples, as the Mega's step counts arrive."""
    f = ekf(imu_orientation_used=False)

    def rate(t):
        return 0.0 if t < 10.0 else 0.95 * min(1.0, (t - 10.0) / 0.3)

    samples = sorted([(i * 0.02, "gyro") for i in range(1, 1001)] + [(0.01 + i * 0.06, "odom") for i in range(333)])
    for t, kind in samples:
        if kind == "gyro":
            f.update_gyro(rate(t), t)
        else:
            f.update_odometry(0.0, rate(t) / 0.95, t)
    true_yaw = 0.95 * 0.15 + 0.95 * (20.0 - 10.3)
    err = abs(math.remainder(f.yaw - true_yaw, 2 * math.pi))
    # the wheels alone: 29 deg off; with the scrub as white noise only, 13.5 deg (it leaked into the bias)
    assert err < math.radians(1.0)
    assert f.state[7] == pytest.approx(1.0 / 0.95 - 1.0, abs=0.005)  # the scrub is learnt as a scale ...
    assert abs(f.state[5]) < 0.001  # ... not as gyro bias


def test_an_imu_yaw_jump_is_rejected_and_the_offset_reanchored():
    f = ekf()
    t = 0.0
    imu_yaw = 1.0  # the board's yaw about north; aligned on the first sample
    for _ in range(100):
        t += 0.02
        f.update_gyro(0.0, t)
        f.update_imu_yaw(imu_yaw, t)
        f.update_odometry(0.0, 0.0, t)
    assert f.rejected["imu_yaw"] == 0
    for _ in range(100):  # the board's yaw jumps by 0.6 rad, the robot does not turn
        t += 0.02
        f.update_gyro(0.0, t)
        f.update_imu_yaw(imu_yaw + 0.6, t)
        f.update_odometry(0.0, 0.0, t)
    assert abs(f.yaw) < math.radians(0.5)
    assert f.reanchored == 1
    assert f.rejected["imu_yaw"] == f.params.imu_yaw_reanchor
    assert f.accepted["imu_yaw"] > 150  # after re-anchoring the new level is used again


def test_a_gyro_spike_is_gated():
    f = ekf(imu_orientation_used=False)
    t = 0.0
    for _ in range(50):
        t += 0.02
        f.update_gyro(0.0, t)
        f.update_odometry(0.3, 0.0, t)
    assert not f.update_gyro(5.0, t + 0.02)
    assert f.rejected["gyro"] == 1


def _turn(f, spikes=(), gyro_until=math.inf):
    """5 s standing, then 8 s turning at 0.8 rad/s (spun up in 0.3 s), the wheels claiming 4.7 %
    more; gyro at 50 Hz (until ``gyro_until``), odometry at 20 Hz between its samples, the samples
    at ``spikes`` s reporting 3.7 rad/s (the Mega's counts across a rosserial clock step)."""
    def rate(t):
        return 0.0 if t < 5.0 else 0.8 * min(1.0, (t - 5.0) / 0.3)

    samples = sorted([(i * 0.02, "gyro") for i in range(1, 651) if i * 0.02 <= gyro_until]
                     + [(0.01 + i * 0.05, "odom") for i in range(260)])
    for t, kind in samples:
        if kind == "gyro":
            f.update_gyro(rate(t), t)
        elif any(abs(t - spike) < 0.025 for spike in spikes):
            f.update_odometry(0.0, 3.7, t)
        else:
            f.update_odometry(0.0, rate(t) * 1.047, t)
    return abs(math.remainder(f.yaw - 0.8 * (0.15 + 13.0 - 5.3), 2 * math.pi))


def test_a_wheel_yaw_rate_spike_is_gated_against_the_gyro():
    f = ekf(imu_orientation_used=False)
    # ungated, the spike's rate was taken and the gyro samples after it rejected against it
    assert _turn(f, spikes=(8.01, 10.01)) < math.radians(1.0)
    assert f.rejected["odometry"] == 2 and f.rejected["gyro"] == 0


def test_without_the_gyro_the_wheels_are_not_gated():
    f = ekf(imu_orientation_used=False)
    err = _turn(f, spikes=(10.01,), gyro_until=7.0)   # the gyro falls silent mid-turn
    assert f.rejected["odometry"] == 0
    # the spike is in the heading (nothing contradicts it), on top of the wheels' scrub
    assert err > _turn(ekf(imu_orientation_used=False), gyro_until=7.0) + math.radians(1.0)


def test_pose_covariance_layout():
    cov = ekf().pose_covariance()
    assert len(cov) == 36
    assert cov[0] > 0 and cov[7] > 0 and cov[35] > 0 and cov[14] == 1e6


@pytest.mark.parametrize("name, value", [("gate", 0.0), ("freq", -1), ("publish_tf", "yes"), ("output_frame", "")])
def test_bad_parameters_are_named(name, value):
    with pytest.raises(ParameterError, match=f"~{name}"):
        ekf(**{name: value})
