"""KLD-sampling bound and the sequential stopping rule."""
import math

import numpy as np
import pytest

from rosshaun_navigation.amcl.kld import BIN_SIZE, kld_limit, kld_sample_count


def test_bound_hand_value():
    # k = 10, err = 0.01, z = 0.99: b = 2/81 = 0.0246914, sqrt(b) = 0.1571348
    #   (1 - 0.0246914 + 0.99 * 0.1571348)^3 = 1.1308721^3 = 1.4462...; n = 9 / 0.02 * 1.4462 = 650.8
    assert kld_limit(10, 0.01, 0.99, 1, 100000) == 651


def test_bound_grows_with_bins_and_is_clamped():
    n = kld_limit(np.arange(1, 400), 0.01, 0.99, 100, 5000)
    assert np.all(np.diff(n) >= 0)
    assert n[0] == 100           # one bin: the chi-square bound is 0 -> min_particles
    assert n.max() == 5000
    assert kld_limit(2, 0.01, 0.99, 500, 5000) == 500  # raw bound 331 < min


def test_tighter_error_needs_more_particles():
    assert kld_limit(50, 0.01, 0.99, 1, 10**6) > kld_limit(50, 0.05, 0.99, 1, 10**6)


def test_one_bin_stops_just_past_the_minimum():
    poses = np.tile([0.1, 0.1, 0.0], (3000, 1))
    assert kld_sample_count(poses, 0.01, 0.99, 100, 3000) == 101


def test_spread_particles_use_the_sequential_bound():
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 1.0, 5000), rng.uniform(0, 1.0, 5000), rng.uniform(-math.pi, math.pi, 5000)])
    n = kld_sample_count(poses, 0.05, 0.99, 10, 5000)
    # replay amcl's loop: add one sample, stop when the count exceeds the bound for the bins so far
    bins = set()
    for i, p in enumerate(poses, start=1):
        bins.add((math.floor(p[0] / BIN_SIZE[0]), math.floor(p[1] / BIN_SIZE[1]), math.floor((p[2] + math.pi) / BIN_SIZE[2]) % 36))
        if i > kld_limit(len(bins), 0.05, 0.99, 10, 5000):
            break
    assert n == i
    assert 10 < n < 5000
