"""SLAM figures of merit: ATE after alignment, occupied-cell precision / recall."""
import numpy as np
import pytest

from rosshaun_navigation.occupancy import OCCUPIED, OccupancyMap
from rosshaun_navigation.slam.evaluation import absolute_trajectory_error, occupied_precision_recall, rasterize
from rosshaun_navigation.slam.geometry import compose


def test_ate_ignores_a_rigid_offset_but_not_distortion():
    rng = np.random.default_rng(0)
    truth = np.column_stack([rng.uniform(0, 10, 50), rng.uniform(0, 5, 50), np.zeros(50)])
    moved = compose(np.array([1.0, -2.0, 0.4]), truth)
    assert absolute_trajectory_error(moved, truth) == pytest.approx(0.0, abs=1e-9)
    noisy = truth.copy()
    noisy[:, :2] += rng.normal(0, 0.1, (50, 2))
    assert absolute_trajectory_error(noisy, truth) == pytest.approx(0.1 * np.sqrt(2), rel=0.2)  # 2-D noise


def test_precision_recall_with_one_cell_tolerance():
    truth = rasterize([(0.0, 0.55, 2.0, 0.55)], [], 0.1, (0.0, 0.0, 0.0), 20, 10)
    shifted = rasterize([(0.0, 0.65, 2.0, 0.65)], [], 0.1, (0.0, 0.0, 0.0), 20, 10)  # one cell off
    assert occupied_precision_recall(shifted, truth) == pytest.approx((1.0, 1.0))
    assert occupied_precision_recall(shifted, truth, tolerance_cells=0) == pytest.approx((0.0, 0.0))
    # half the wall mapped, plus as many cells of phantom obstacles elsewhere (some off the raster)
    half = OccupancyMap.empty(30, 10, 0.1, (-1.0, 0.0, 0.0), value=0)
    half.data[5, 10:20] = OCCUPIED
    half.data[9, 0:10] = OCCUPIED
    precision, recall = occupied_precision_recall(half, truth)
    assert precision == pytest.approx(0.5)
    assert recall == pytest.approx(11 / 20)  # ten mapped cells + the tolerance reaches one more


def test_circles_are_rasterized_as_outlines():
    grid = rasterize([], [(1.0, 1.0, 0.3)], 0.05, (0.0, 0.0, 0.0), 40, 40)
    assert grid.data[grid.world_to_cell(1.3, 1.0)[::-1]] == OCCUPIED
    assert grid.data[grid.world_to_cell(1.0, 1.0)[::-1]] == 0
