"""Cluster estimate: heaviest cluster, its mean and covariance."""
import math

import numpy as np
import pytest

from rosshaun_navigation.amcl.cluster import clusters


def square(cx, cy, yaw, d=0.1, dyaw=0.1):
    return np.array([[cx - d, cy - d, yaw - dyaw], [cx + d, cy - d, yaw + dyaw],
                     [cx - d, cy + d, yaw - dyaw], [cx + d, cy + d, yaw + dyaw]])


def test_heaviest_cluster_with_hand_worked_covariance():
    poses = np.vstack([square(1.2, 1.2, 0.0), square(4.2, 1.2, 1.0)])
    weights = np.array([0.175] * 4 + [0.075] * 4)
    found = clusters(poses, weights)
    assert len(found) == 2
    best = found[0]
    assert best.weight == pytest.approx(0.7)
    assert best.mean == pytest.approx([1.2, 1.2, 0.0], abs=1e-9)
    # var x = var y = 0.1^2; cov xy = 0 (corners); yaw: -2 ln |mean of e^{i yaw}| = -2 ln cos 0.1
    assert best.covariance[0, 0] == pytest.approx(0.01)
    assert best.covariance[1, 1] == pytest.approx(0.01)
    assert best.covariance[0, 1] == pytest.approx(0.0, abs=1e-12)
    assert best.covariance[2, 2] == pytest.approx(-2.0 * math.log(math.cos(0.1)))
    assert found[1].weight == pytest.approx(0.3)
    assert found[1].mean[:2] == pytest.approx([4.2, 1.2])


def test_heading_bins_wrap_at_pi():
    poses = np.array([[0.2, 0.2, math.pi - 0.02], [0.2, 0.2, -math.pi + 0.02]])
    found = clusters(poses, np.array([0.5, 0.5]))
    assert len(found) == 1
    assert abs(found[0].mean[2]) == pytest.approx(math.pi)


def test_adjacent_bins_join_and_gaps_split():
    line = np.column_stack([np.arange(0.1, 3.0, 0.4), np.full(8, 0.2), np.zeros(8)])
    assert len(clusters(line, np.ones(8))) == 1
    apart = np.array([[0.2, 0.2, 0.0], [1.3, 0.2, 0.0]])   # bins 0 and 2: not adjacent
    assert len(clusters(apart, np.ones(2))) == 2
