"""Odometry motion models against hand-worked values."""
import math

import numpy as np
import pytest

from rosshaun_navigation.amcl.motion import angle_diff, noise_std, odometry_delta, sample_motion


def test_odometry_delta_quarter_turn_arc():
    rot1, trans, rot2 = odometry_delta((0.0, 0.0, 0.0), (1.0, 1.0, math.pi / 2))
    assert trans == pytest.approx(math.sqrt(2.0))
    assert rot1 == pytest.approx(math.pi / 4)
    assert rot2 == pytest.approx(math.pi / 4)


def test_odometry_delta_ignores_heading_of_tiny_translation():
    rot1, trans, rot2 = odometry_delta((0.0, 0.0, 0.0), (0.005, 0.005, 0.3))
    assert rot1 == 0.0
    assert rot2 == pytest.approx(0.3)


# alphas (0.1, 0.2, 0.3, 0.4), rot1 = rot2 = pi/4, trans = sqrt(2):
#   v_rot = 0.1 * (pi/4)^2 + 0.2 * 2 = 0.0616850 + 0.4 = 0.4616850
#   v_trans = 0.3 * 2 + 0.4 * (pi/4)^2 * 2 = 0.6 + 0.4934802 = 1.0934802
ALPHAS = (0.1, 0.2, 0.3, 0.4)


def test_diff_uses_variance_expression_as_std_like_amcl():
    sd = noise_std("diff", ALPHAS, math.pi / 4, math.sqrt(2.0), math.pi / 4)
    assert sd == pytest.approx((0.4616850, 1.0934802, 0.4616850), abs=1e-6)


def test_diff_corrected_uses_square_root():
    sd = noise_std("diff-corrected", ALPHAS, math.pi / 4, math.sqrt(2.0), math.pi / 4)
    assert sd == pytest.approx((math.sqrt(0.4616850), math.sqrt(1.0934802), math.sqrt(0.4616850)), abs=1e-6)


def test_driving_backwards_is_not_a_half_turn():
    # straight back 1 m: rot1 = pi, rot2 = -pi; their noise counts as 0 rotation
    rot1, trans, rot2 = odometry_delta((0.0, 0.0, 0.0), (-1.0, 0.0, 0.0))
    assert abs(rot1) == pytest.approx(math.pi)
    sd = noise_std("diff-corrected", ALPHAS, rot1, trans, rot2)
    assert sd == pytest.approx((math.sqrt(0.2), math.sqrt(0.3), math.sqrt(0.2)))


def test_noise_free_motion_moves_each_particle_in_its_own_frame():
    poses = np.array([[1.0, 2.0, math.pi / 2], [0.0, 0.0, math.pi]])
    sample_motion(poses, (5.0, 5.0, 0.0), (6.0, 5.0, 0.5), (0.0, 0.0, 0.0, 0.0), np.random.default_rng(0), "diff")
    assert poses[0] == pytest.approx([1.0, 3.0, math.pi / 2 + 0.5])
    assert poses[1] == pytest.approx([-1.0, 0.0, float(angle_diff(math.pi + 0.5, 0.0))])


def test_sampled_spread_matches_model():
    n = 20000
    poses = np.zeros((n, 3))
    sample_motion(poses, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), ALPHAS, np.random.default_rng(3), "diff-corrected")
    # straight 1 m: sd_trans = sqrt(0.3) along x; heading sd = sqrt(2 * 0.2) (rot1 + rot2 noise)
    assert poses[:, 0].mean() == pytest.approx(1.0 * np.exp(-0.2 / 2), abs=0.03)  # E[cos(rot1 noise)] shrinks x
    assert np.std(poses[:, 2]) == pytest.approx(math.sqrt(0.4), rel=0.05)
