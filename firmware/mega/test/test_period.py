"""Step period p = 2 pi 10^6 / (omega S M delta) [us] (thesis eq. 4.10) and its timer settings."""
import math

import pytest

F_CPU = 16_000_000


@pytest.mark.parametrize("omega, steps_per_rev, expected_us", [
    # U = 200 * 16 * 1 = 3200: 2 pi 10^6 / 3200 = 1963.4954 us at 1 rad/s.
    (1.0, 3200, 1963.4954),
    (4.0, 3200, 490.87385),      # the robot's max_wheel_speed
    (-1.0, 3200, 1963.4954),     # the sign only sets DIR
    (0.5, 3200, 3926.9908),
    (math.pi, 3200, 625.0),      # half a turn per second: 1600 steps/s
    (2 * math.pi, 400, 2500.0),  # a full-step motor, 200 * 2 * 1: 400 steps/s
    (1.0, 200 * 16 * 3.0, 654.49847),  # 3:1 gear
])
def test_period_matches_hand_worked_values(mega, omega, steps_per_rev, expected_us):
    assert mega.period(omega, steps_per_rev) == pytest.approx(expected_us, rel=1e-6)


def test_zero_speed_is_no_period(mega):
    assert mega.period(0.0, 3200) == 0.0


@pytest.mark.parametrize("period_us, prescaler, top", [
    (1963.4954, 1, 31415),   # 31415.9 ticks -> 31416 counts
    (490.87385, 1, 7853),    # 7853.98 ticks
    (4096.0, 1, 65535),      # exactly the 16-bit range
    (4100.0, 8, 8199),       # 65600 ticks / 8
    (19634.954, 8, 39269),   # 0.1 rad/s: 314159 ticks / 8 = 39269.9
    (1.0e6, 256, 62499),     # 1 s
    (4.0e6, 1024, 62499),    # 4 s
])
def test_timer_setting_picks_the_finest_prescaler(mega, period_us, prescaler, top):
    setting = mega.timer(period_us, F_CPU)
    assert (setting["prescaler"], setting["top"]) == (prescaler, top)
    assert setting["cs_bits"] == [1, 8, 64, 256, 1024].index(prescaler) + 1
    # The period really produced is within half a count of the one asked for.
    assert abs(setting["period_us"] - period_us) <= 0.5 * prescaler * 1e6 / F_CPU + 1e-3


def test_stop_and_too_slow_have_no_timer_setting(mega):
    assert mega.timer(0.0, F_CPU) is None
    assert mega.timer(5.0e6, F_CPU) is None  # beyond 65536 * 1024 / 16 MHz = 4.19 s


def test_speed_error_from_timer_quantisation_is_small_at_driving_speeds(mega):
    for omega in (0.2, 0.5, 1.0, 2.0, 4.0):
        period = mega.period(omega, 3200)
        real = mega.timer(period, F_CPU)["period_us"]
        assert abs(real / period - 1.0) < 1e-4, omega
