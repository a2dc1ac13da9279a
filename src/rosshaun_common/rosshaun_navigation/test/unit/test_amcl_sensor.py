"""Laser models against hand-worked values on small synthetic maps."""
import math

import numpy as np
import pytest

from rosshaun_navigation.amcl.params import AmclParams
from rosshaun_navigation.amcl.sensor import Beams, LaserModel, select_beams
from rosshaun_navigation.occupancy import OccupancyMap


def one_obstacle_map():
    """4 m x 4 m free map at 0.1 m, origin (-2, -2); one occupied cell centred on (1.05, 0.05)."""
    grid = OccupancyMap.empty(40, 40, 0.1, (-2.0, -2.0, 0.0), value=0)
    col, row = grid.world_to_cell(1.05, 0.05)
    grid.data[row, col] = 100
    return grid


def params(**kw):
    return AmclParams(laser_z_hit=0.95, laser_z_rand=0.05, laser_sigma_hit=0.2, laser_likelihood_max_dist=2.0, **kw)


def test_distance_field_is_metric_and_capped():
    model = LaserModel(one_obstacle_map(), params())
    col, row = model.grid.world_to_cell(0.55, 0.05)
    assert model.distance[row, col] == pytest.approx(0.5)
    col, row = model.grid.world_to_cell(1.05, 0.35)
    assert model.distance[row, col] == pytest.approx(0.3)
    assert model.distance.max() == pytest.approx(2.0)


def test_likelihood_field_hand_values():
    # particle at (0.05, 0.05) facing +x; beam of 0.5 m ends 0.5 m short of the obstacle:
    #   pz = 0.95 * exp(-0.25 / (2 * 0.04)) + 0.05 / 5 = 0.95 * 0.0439369 + 0.01 = 0.0517401
    # beam of 1.0 m ends in the obstacle cell: pz = 0.95 + 0.01 = 0.96
    model = LaserModel(one_obstacle_map(), params(laser_model_type="likelihood_field"))
    beams = Beams(np.array([0.5, 1.0]), np.array([0.0, 0.0]), 5.0)
    w = model.weights(np.array([[0.05, 0.05, 0.0]]), beams, (0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(1.0 + 0.0517401 ** 3 + 0.96 ** 3, rel=1e-5)


def test_likelihood_field_prob_multiplies_beams():
    model = LaserModel(one_obstacle_map(), params(laser_model_type="likelihood_field_prob"))
    beams = Beams(np.array([0.5, 1.0]), np.array([0.0, 0.0]), 5.0)
    w = model.weights(np.array([[0.05, 0.05, 0.0]]), beams, (0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(0.0517401 * 0.96, rel=1e-5)


def test_likelihood_field_prob_temperature_takes_the_root_of_the_product():
    model = LaserModel(one_obstacle_map(), params(laser_model_type="likelihood_field_prob",
                                                  laser_likelihood_temperature=2.0))
    beams = Beams(np.array([0.5, 1.0]), np.array([0.0, 0.0]), 5.0)
    w = model.weights(np.array([[0.05, 0.05, 0.0]]), beams, (0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(math.sqrt(0.0517401 * 0.96), rel=1e-5)


def test_temperature_below_one_is_refused_by_name():
    with pytest.raises(ValueError, match="laser_likelihood_temperature"):
        params(laser_likelihood_temperature=0.5)


def test_end_points_off_the_map_score_as_max_distance():
    model = LaserModel(one_obstacle_map(), params(laser_model_type="likelihood_field_prob"))
    beams = Beams(np.array([4.0]), np.array([math.pi]), 5.0)
    w = model.weights(np.array([[0.0, 0.0, 0.0]]), beams, (0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(0.95 * math.exp(-4.0 / 0.08) + 0.01)


def test_laser_offset_and_particle_heading_are_applied():
    # particle at (0.05, 1.05) facing -y (yaw -pi/2), laser mounted 0.5 m ahead: laser at
    # (0.05, 0.55); a 0.5 m beam to the laser's left (bearing +pi/2, i.e. +x) ends at
    # (0.55, 0.55), hypot(0.5, 0.5) = 0.7071 m from the obstacle centre (1.05, 0.05): d^2 = 0.5
    model = LaserModel(one_obstacle_map(), params(laser_model_type="likelihood_field_prob"))
    beams = Beams(np.array([0.5]), np.array([math.pi / 2]), 5.0)
    w = model.weights(np.array([[0.05, 1.05, -math.pi / 2]]), beams, (0.5, 0.0, 0.0))
    assert w[0] == pytest.approx(0.95 * math.exp(-0.5 / 0.08) + 0.01, rel=1e-3)


def test_true_pose_scores_higher_than_shifted_pose():
    grid = OccupancyMap.empty(60, 60, 0.1, (0.0, 0.0, 0.0), value=0)
    grid.data[0, :] = grid.data[-1, :] = grid.data[:, 0] = grid.data[:, -1] = 100
    grid.data[20:40, 35] = 100
    for model_type in ("likelihood_field", "likelihood_field_prob", "beam"):
        model = LaserModel(grid, params(laser_model_type=model_type))
        angles = np.linspace(-2.0, 2.0, 41)
        truth = np.array([[2.0, 3.0, 0.3]])
        ranges = model.ray_cast(np.full(41, 2.0), np.full(41, 3.0), 0.3 + angles, 5.0)
        beams = Beams(ranges, angles, 5.0)
        w = model.weights(np.vstack([truth, truth + [0.3, 0.0, 0.0], truth + [0.0, 0.0, 0.2]]), beams, (0.0, 0.0, 0.0))
        assert w[0] > w[1] and w[0] > w[2], model_type


def test_ray_cast_stops_at_first_non_free_cell():
    grid = OccupancyMap.empty(50, 10, 0.1, (0.0, 0.0, 0.0), value=0)
    grid.data[:, 30] = 100        # wall whose near face is x = 3.0
    grid.data[:, 10] = -1         # unknown cells also stop a ray (amcl's map_calc_range)
    model = LaserModel(grid, params(laser_model_type="beam"))
    r = model.ray_cast(np.array([1.55, 1.55, 1.55]), np.array([0.55, 0.55, 0.55]), np.array([0.0, math.pi, math.pi / 2]), 5.0)
    assert r[0] == pytest.approx(1.5, abs=0.1)
    assert r[1] == pytest.approx(0.5, abs=0.1)
    assert r[2] == pytest.approx(0.5, abs=0.1)  # off the top of the grid


def test_beam_model_hand_values():
    # wall at x = 3.0; laser at (1.0, 0.5) facing +x: expected range 2.0 m (cell edge at 3.0)
    grid = OccupancyMap.empty(50, 10, 0.1, (0.0, 0.0, 0.0), value=0)
    grid.data[:, 30] = 100
    p = params(laser_model_type="beam", laser_z_short=0.1, laser_z_max=0.05, laser_lambda_short=0.1)
    model = LaserModel(grid, p)
    pose = np.array([[1.0, 0.55, 0.0]])
    expected = model.ray_cast(np.array([1.0]), np.array([0.55]), np.array([0.0]), 5.0)[0]
    assert expected == pytest.approx(2.0, abs=1e-9)
    # 1.8 m reading: z = -0.2: 0.95 * exp(-0.04 / 0.08) + 0.1 * 0.1 * exp(-0.18) + 0.05 / 5
    pz_short = 0.95 * math.exp(-0.5) + 0.01 * math.exp(-0.18) + 0.01
    # max-range reading 5.0: z = 3.0: 0.95 * exp(-9 / 0.08) ~ 0, + z_max 0.05
    pz_max = 0.95 * math.exp(-9.0 / 0.08) + 0.05
    w = model.weights(pose, Beams(np.array([1.8, 5.0]), np.array([0.0, 0.0]), 5.0), (0.0, 0.0, 0.0))
    assert w[0] == pytest.approx(1.0 + pz_short ** 3 + pz_max ** 3, rel=1e-6)


def test_select_beams_drops_invalid_before_subsampling():
    ranges = np.array([np.nan, 1.0, 0.01, 2.0, 5.0, np.inf, 3.0, np.nan, 4.0, 6.0])
    beams = select_beams(ranges, -0.9, 0.2, 0.1, 5.0, 3, keep_max_range=False)
    # valid (not NaN, >= 0.1, < 5.0): indices 1, 3, 6, 8 -> 3 evenly spaced: 1, 6 (or 3), 8
    assert len(beams.ranges) == 3
    assert beams.ranges[0] == 1.0 and beams.ranges[-1] == 4.0
    assert beams.bearings[0] == pytest.approx(-0.7)
    assert np.all(np.isfinite(beams.ranges))


def test_select_beams_keeps_max_range_readings_for_the_beam_model():
    ranges = np.array([1.0, np.inf, 5.0, 7.0, np.nan])
    beams = select_beams(ranges, 0.0, 0.1, 0.1, 5.0, 10, keep_max_range=True)
    assert list(beams.ranges) == [1.0, 5.0, 5.0]


def test_scan_fit_counts_end_points_on_the_map_at_the_true_pose_not_at_a_lost_one():
    # a 6 m room with a wall segment inside; the scan is ray cast from the true pose
    grid = OccupancyMap.empty(60, 60, 0.1, (0.0, 0.0, 0.0), value=0)
    grid.data[0, :] = grid.data[-1, :] = grid.data[:, 0] = grid.data[:, -1] = 100
    grid.data[20:40, 35] = 100
    model = LaserModel(grid, params())
    angles = np.linspace(-2.0, 2.0, 81)
    ranges = model.ray_cast(np.full(81, 2.0), np.full(81, 3.0), 0.3 + angles, 10.0)
    ranges[:10] = 10.0                       # max-range readings have no end point
    beams = Beams(ranges, angles, 10.0)
    points, fitting = model.scan_fit((2.0, 3.0, 0.3), beams, (0.0, 0.0, 0.0), 0.3)
    assert points == 71 and fitting == 71
    _, lost = model.scan_fit((2.8, 2.2, 0.9), beams, (0.0, 0.0, 0.0), 0.3)   # 1.1 m and 34 deg off
    assert lost < 0.5 * points
    _, near = model.scan_fit((2.1, 3.0, 0.3), beams, (0.0, 0.0, 0.0), 0.3)   # 0.1 m off: still fits
    assert near > 0.9 * points
    assert model.scan_fit((2.0, 3.0, 0.3), Beams(np.full(5, 10.0), angles[:5], 10.0), (0.0, 0.0, 0.0), 0.3) == (0, 0)
