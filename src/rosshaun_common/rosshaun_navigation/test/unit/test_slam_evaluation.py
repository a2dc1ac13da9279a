"""SLAM figures of merit: ATE after alignment, occupied-cell precision / recall."""
import numpy as np
import pytest

from rosshaun_navigation.occupancy import OCCUPIED, OccupancyMap
from rosshaun_navigation.slam.evaluation import (absolute_trajectory_error, occupied_precision_recall, rasterize,
                                                 visible_cells)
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


def test_visible_cells_leave_out_surfaces_behind_obstacles_and_out_of_range():
    # a near wall at x = 1, a wall hidden behind it at x = 1.5, a far wall at x = 4.05 beyond range
    truth = rasterize([(1.0, 0.0, 1.0, 2.0), (1.5, 0.5, 1.5, 1.5), (4.05, 0.0, 4.05, 2.0)], [], 0.1,
                      (0.0, 0.0, 0.0), 50, 20)
    angles = np.radians(np.arange(-60.0, 60.0, 0.5))
    seen = visible_cells(truth, [(0.2, 1.0, 0.0)], angles, max_range=3.0)
    near = truth.world_to_cell(1.0, 1.0)
    hidden = truth.world_to_cell(1.5, 1.0)
    far = truth.world_to_cell(4.05, 1.0)
    assert seen[near[::-1]] and not seen[hidden[::-1]] and not seen[far[::-1]]
    assert seen.sum() == seen[:, near[0]].sum()  # only the near wall
    # recall over the visible cells only: a map of the near wall finds all of them
    mapped = rasterize([(1.0, 0.0, 1.0, 2.0)], [], 0.1, (0.0, 0.0, 0.0), 50, 20)
    precision, recall = occupied_precision_recall(mapped, truth, observable=seen)
    assert precision == pytest.approx(1.0) and recall == pytest.approx(1.0)
    assert occupied_precision_recall(mapped, truth)[1] < 0.6
