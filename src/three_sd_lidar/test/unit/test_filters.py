"""The thesis's filters (4.2.4), checked against its numbers and rules."""
import math

import numpy as np
import pytest

from three_sd_lidar.filters import (
    SectorLayout, best_or_mean, best_or_mean_array, chord_ranges, fuse_sweep, interpolate_gaps,
    near_range_filter)

STEP = math.radians(0.46875)
EPS, WEIGHT = 0.2, 0.7


@pytest.mark.parametrize("a, b, expected", [
    (2.0, 0.3, 0.3),                        # IR folds over below 0.4 m: the echo wins
    (0.0, 0.39, 0.39),
    (0.0, 0.0, 0.0),                        # nothing from either
    (0.0, 1.5, 1.5),                        # only the echo
    (1.5, 0.0, 1.5),                        # only the IR
    (1.0, 1.1, 0.7 * 1.0 + 0.3 * 1.1),      # within eps: weighted
    (1.0, 0.9, 0.7 * 1.0 + 0.3 * 0.9),
    (1.0, 1.2, 1.0),                        # at the eps border (strict): IR
    (1.0, 0.8, 1.0),
    (3.0, 1.0, 3.0),                        # far apart: IR
    (0.5, 0.4, 0.7 * 0.5 + 0.3 * 0.4),      # 0.4 itself is not "below 0.4"
])
def test_best_or_mean_truth_table(a, b, expected):
    assert best_or_mean(a, b, EPS, WEIGHT) == pytest.approx(expected)
    assert best_or_mean_array([a], [b], EPS, WEIGHT)[0] == pytest.approx(expected)


def test_best_or_mean_array_matches_scalar_on_random_inputs():
    rng = np.random.default_rng(4)
    a = rng.choice([0.0, 0.3, 0.9, 1.0, 2.5], 500) + rng.uniform(0, 0.3, 500) * rng.integers(0, 2, 500)
    b = rng.choice([0.0, 0.2, 0.95, 1.05, 3.0], 500) + rng.uniform(0, 0.3, 500) * rng.integers(0, 2, 500)
    expected = [best_or_mean(x, y, EPS, WEIGHT) for x, y in zip(a, b)]
    assert best_or_mean_array(a, b, EPS, WEIGHT) == pytest.approx(expected)


def test_sectors_follow_the_ultrasonic_offset():
    layout = SectorLayout.from_angles(470, STEP, math.radians(22))
    assert layout.us_offset_steps == 47
    assert list(layout.sector([0, 46, 47, 234, 422, 423, 469])) == [1, 1, 2, 2, 2, 3, 3]


def test_fuse_sweep_puts_each_echo_on_the_ray_it_saw():
    layout = SectorLayout(ray_count=20, us_offset_steps=5)
    ir = np.full(20, 2.0)
    left = np.zeros(20)
    right = np.zeros(20)
    left[3] = 0.3     # seen at step 3 by the left sensor: ray 8
    right[12] = 0.25  # seen at step 12 by the right sensor: ray 7
    right[2] = 0.1    # step 2 looks at ray -3: outside the sweep, dropped
    left[17] = 0.2    # step 17 looks at ray 22: outside, dropped
    fused = fuse_sweep(ir, left, right, layout, EPS, WEIGHT)
    expected = np.full(20, 2.0)
    expected[8] = 0.3
    expected[7] = 0.25
    assert fused == pytest.approx(expected)


def test_fuse_sweep_takes_far_ultrasonic_only_echoes_only_below_the_fill_limit():
    layout = SectorLayout(ray_count=12, us_offset_steps=0)
    ir = np.array([0, 0, 0, 0, 3.0, 3.0, 0, 0, 0, 0, 0, 0])
    left = np.zeros(12)
    left[[1, 2]] = 1.6       # grass echoes where the IR sees nothing: dropped
    left[[8, 9]] = 0.7       # a near object the IR misses (glass): kept
    left[4] = 1.5            # an echo on a ray with an IR value is fused as before (IR wins)
    fused = fuse_sweep(ir, left, np.zeros(12), layout, EPS, WEIGHT, us_fill_max_range=1.0)
    expected = ir.copy()
    expected[[8, 9]] = 0.7
    assert fused == pytest.approx(expected)
    thesis = fuse_sweep(ir, left, np.zeros(12), layout, EPS, WEIGHT)
    assert thesis[[1, 2]] == pytest.approx([1.6, 1.6])


def test_fuse_sweep_keeps_ultrasonic_only_ranges_only_with_a_neighbour_that_agrees():
    layout = SectorLayout(ray_count=16, us_offset_steps=0)
    ir = np.zeros(16)
    ir[12:] = 2.0
    left = np.zeros(16)
    left[2] = 0.3                       # a lone droplet echo: dropped
    left[[6, 7, 8]] = [0.5, 0.52, 0.55] # an object filling the cone over several rays: kept
    left[13] = 0.2                      # a lone near echo overriding the IR: dropped, the IR stays
    fused = fuse_sweep(ir, left, np.zeros(16), layout, EPS, WEIGHT, us_support_window=2,
                       us_support_tolerance=0.1)
    expected = ir.copy()
    expected[[6, 7, 8]] = [0.5, 0.52, 0.55]
    expected[13] = 0.0
    assert fused == pytest.approx(expected)


def test_near_range_filter_removes_isolated_near_values_only():
    r = np.array([0.5, 2.0, 2.0,                # at the scan's start: no left side, kept
                  2.0, 2.0, 0.5, 2.0, 2.0,      # isolated: removed
                  2.0, 0.6, 0.6, 0.6, 0.6, 0.6, 2.0,  # a real near object wider than the window: kept
                  2.0, 0.0, 0.7, 0.0, 2.0,      # zeros are ignored as neighbours: removed
                  2.0, 0.7, 0.75, 2.0])         # a near neighbour within the window: kept
    out = near_range_filter(r, threshold=0.8, window=2)
    expected = r.copy()
    expected[[5, 17]] = 0.0
    assert out == pytest.approx(expected)


def test_chord_construction_reproduces_the_thesis_example():
    # Ranges 2.3 m and 3.0 m, four steps apart (beta = 1.875 deg); thesis eqs. 4.5-4.7.
    assert chord_ranges(2.3, 3.0, 4, STEP) == pytest.approx([2.44225, 2.60344, 2.7876], abs=5e-5)


def test_chord_points_lie_on_the_straight_line():
    rng = np.random.default_rng(1)
    for _ in range(50):
        r0, r1 = rng.uniform(0.5, 5.0, 2)
        steps = int(rng.integers(3, 11))
        r = chord_ranges(r0, r1, steps, STEP)
        phi = np.arange(0, steps + 1) * STEP
        ranges = np.concatenate([[r0], r, [r1]])
        x, y = ranges * np.cos(phi), ranges * np.sin(phi)
        cross = (x[1:-1] - x[0]) * (y[-1] - y[0]) - (y[1:-1] - y[0]) * (x[-1] - x[0])
        assert np.abs(cross).max() < 1e-9


def test_interpolation_of_gaps():
    r = np.array([0.0, 2.0, 0.0, 3.0,            # one missing: mean; leading 0 stays
                  2.3, 0.0, 0.0, 0.0, 3.0,       # three missing: chord
                  1.0] + [0.0] * 10 + [1.0, 0.0])  # 11 apart: too long, and a trailing 0
    out = interpolate_gaps(r, STEP, max_steps=10)
    assert out[0] == 0.0 and out[2] == pytest.approx(2.5)
    assert out[5:8] == pytest.approx([2.44225, 2.60344, 2.7876], abs=5e-5)
    assert np.all(out[10:20] == 0.0) and out[-1] == 0.0
    # Exactly ten apart is still filled.
    r2 = np.array([1.0] + [0.0] * 9 + [1.0])
    assert np.all(interpolate_gaps(r2, STEP, max_steps=10) > 0.99)
