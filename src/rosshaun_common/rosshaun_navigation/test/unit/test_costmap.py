"""Costmap layers and inflation (rosshaun_navigation.move_base.costmap)."""
import math

import numpy as np
import pytest

from rosshaun_navigation.move_base.costmap import (INSCRIBED, LETHAL, NO_INFORMATION, Costmap, Footprint,
                                                   inflate, inflation_cost)
from rosshaun_navigation.move_base.params import CostmapParams, footprint_from_dimensions
from rosshaun_navigation.occupancy import OccupancyMap

RES = 0.05


def test_inflation_cost_matches_costmap_2d_formula():
    # costmap_2d: 254 on the obstacle, 253 inside the inscribed radius, then
    # floor(252 * exp(-factor * (d - inscribed))).
    assert inflation_cost(0.0, 0.2, 10.0) == LETHAL
    assert inflation_cost(0.2, 0.2, 10.0) == INSCRIBED
    assert inflation_cost(0.3, 0.2, 10.0) == math.floor(252 * math.exp(-1.0))  # 92
    assert inflation_cost(0.5, 0.2, 5.0) == math.floor(252 * math.exp(-1.5))   # 56


def test_inflate_single_obstacle_values_by_distance():
    costs = np.zeros((41, 41), np.uint8)
    costs[20, 20] = LETHAL
    out = inflate(costs, RES, inscribed_radius=0.2, inflation_radius=0.5, cost_scaling_factor=10.0)
    assert out[20, 20] == LETHAL
    assert out[20, 24] == INSCRIBED                          # 0.20 m
    assert out[20, 26] == math.floor(252 * math.exp(-1.0))   # 0.30 m
    assert out[23, 24] == math.floor(252 * math.exp(-10 * (0.25 - 0.2)))  # 3-4-5 cells: 0.25 m
    assert out[20, 30] == math.floor(252 * math.exp(-3.0))   # 0.50 m, the inflation radius
    assert out[20, 31] == 0                                  # beyond it
    # Costs fall off monotonically along a row.
    row = out[20, 20:31].astype(int)
    assert np.all(np.diff(row) <= 0)


def test_inflation_overwrites_unknown_only_from_inscribed():
    costs = np.full((1, 20), NO_INFORMATION, np.uint8)
    costs[0, 0] = LETHAL
    out = inflate(costs, RES, 0.1, 0.5, 10.0)
    assert list(out[0, :3]) == [LETHAL, INSCRIBED, INSCRIBED]
    assert out[0, 4] == NO_INFORMATION  # 0.2 m: an inflated cost below INSCRIBED leaves unknown alone


def test_footprint_radii_from_robot_dimensions():
    fp = Footprint.from_polygon(footprint_from_dimensions(), padding=0.0)
    xs = [p[0] for p in fp.polygon]
    ys = [p[1] for p in fp.polygon]
    assert max(xs) == pytest.approx(0.43)      # the bumper bar is the front
    assert min(xs) == pytest.approx(0.10 - 0.31)
    assert max(ys) == pytest.approx((0.42 + 0.05) / 2)   # the wheels stick out past the chassis
    assert fp.inscribed_radius == pytest.approx(0.21)
    assert fp.circumscribed_radius == pytest.approx(math.hypot(0.43, 0.235))


def _open_field(width=80, height=80, origin=(-2.0, -2.0)):
    return OccupancyMap.empty(width, height, RES, (origin[0], origin[1], 0.0), value=0)


def _costmap(grid=None, **overrides):
    params = CostmapParams(**overrides)
    return Costmap(params, Footprint.circle(0.2), grid if grid is not None else _open_field())


def test_static_layer_marks_map_obstacles_and_unknown():
    grid = _open_field()
    grid.data[40, 50] = 100
    grid.data[10, 10] = -1
    tracked = _costmap(grid, track_unknown_space=True)
    assert tracked.cost_at(0.525, 0.025)[()] == LETHAL   # col 50, row 40
    assert tracked.cost_at(-1.475, -1.475)[()] == NO_INFORMATION
    untracked = _costmap(grid)
    assert untracked.cost_at(-1.475, -1.475)[()] == 0


def test_scan_marks_hits_and_clears_along_rays():
    cm = _costmap()
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.0], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(1.0, 0.0)[()] == LETHAL
    # The obstacle moved away: a longer ray through the same cell clears it.
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.8], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(1.0, 0.0)[()] == 0
    assert cm.cost_at(1.8, 0.0)[()] == 0          # beyond confirm_range: one scan is not enough
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.82], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(1.82, 0.0)[()] == LETHAL    # the next scan hits it (within a cell) again


def test_far_echo_that_the_next_scan_sees_through_never_marks():
    cm = _costmap()
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.4], 0.05, 5.0)    # a grass echo merged into the scan
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [3.0], 0.05, 5.0)    # the next sweep sees the fence behind
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.4], 0.05, 5.0)    # another echo there: first again
    cm.update()
    assert cm.cost_at(1.4, 0.0)[()] == 0


def test_a_hit_only_one_ray_sees_does_not_mark_but_a_surface_does():
    cm = _costmap()
    angles = np.radians([-1.0, -0.5, 0.0, 0.5, 1.0])
    cm.mark_and_clear_scan(0.0, 0.0, angles, [3.0, 3.0, 0.7, 3.0, 3.0], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(0.7, 0.0)[()] == 0
    cm.mark_and_clear_scan(0.0, 0.0, angles, [3.0, 0.7, 0.7, 0.7, 3.0], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(0.7, 0.0)[()] == LETHAL
    assert cm.params.mark_single_ray_hits is False


def test_footprint_clearing_removes_marks_under_the_robot():
    cm = _costmap()
    cm.mark_and_clear_scan(0.0, 0.0, np.radians([-0.5, 0.0, 0.5]), [0.1, 0.1, 0.1], 0.02, 5.0)
    cm.update()
    assert cm.cost_at(0.1, 0.0)[()] == LETHAL
    cm.update((0.0, 0.0, 0.0))                   # the robot (radius 0.2) stands there
    assert cm.cost_at(0.1, 0.0)[()] < INSCRIBED


def test_scan_beyond_obstacle_range_clears_but_does_not_mark():
    cm = _costmap(obstacle_range=1.0, raytrace_range=1.8)
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [0.6], 0.05, 5.0)
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [1.5], 0.05, 5.0)  # hit too far to mark, but clears 0.6
    cm.update()
    assert cm.cost_at(0.6, 0.0)[()] == 0
    assert cm.cost_at(1.5, 0.0)[()] == 0
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [0.6], 0.05, 5.0)
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [math.inf], 0.05, 5.0)  # no return clears to raytrace_range
    cm.update()
    assert cm.cost_at(0.6, 0.0)[()] == 0


def test_static_obstacles_survive_clearing_rays():
    grid = _open_field()
    col, row = grid.world_to_cell(1.0, 0.0)
    grid.data[row, col] = 100
    cm = _costmap(grid)
    cm.mark_and_clear_scan(0.0, 0.0, [0.0], [math.inf], 0.05, 5.0)
    cm.update()
    assert cm.cost_at(1.0, 0.0)[()] == LETHAL


def test_range_cone_marks_arc_and_clears_inside():
    cm = _costmap(range_obstacle_range=1.0, range_clear_range=1.5)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.8, 0.16, 6.0)
    cm.update()
    assert cm.cost_at(0.8, 0.0)[()] == LETHAL
    assert cm.cost_at(0.8 * math.cos(0.2), 0.8 * math.sin(0.2))[()] == LETHAL  # inside the 15 deg half-cone
    assert cm.cost_at(0.3, 0.0)[()] < INSCRIBED
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), math.inf, 0.16, 6.0)  # no echo: clears
    cm.update()
    assert cm.cost_at(0.8, 0.0)[()] == 0
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 1.3, 0.16, 6.0)  # echo beyond marking range
    cm.update()
    assert cm.cost_at(1.3, 0.0)[()] == 0


def test_range_echo_explained_by_a_known_obstacle_marks_no_arc():
    grid = _open_field()
    edge = math.radians(14.0)                       # a fence post at the cone's edge answers
    col, row = grid.world_to_cell(0.8 * math.cos(edge), 0.8 * math.sin(edge))
    grid.data[row, col] = 100
    cm = _costmap(grid, range_obstacle_range=1.0)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.8, 0.16, 6.0)
    cm.update()
    other = math.radians(-10.0)
    assert cm.cost_at(0.8 * math.cos(other), 0.8 * math.sin(other))[()] < INSCRIBED   # no false wall
    assert not (cm.proximity == LETHAL).any()


def test_unconfirmed_range_echo_clears_up_to_itself_only():
    cm = _costmap(range_obstacle_range=1.0, range_clear_range=1.5)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.5, 0.16, 6.0)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.9, 0.16, 6.0, mark=False)
    cm.update()
    assert cm.cost_at(0.5, 0.0)[()] == 0             # cleared: the cone saw past it
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.5, 0.16, 6.0)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.3, 0.16, 6.0, mark=False)
    cm.update()
    xs, ys = cm.cell_to_world(*np.nonzero(cm.proximity == LETHAL)[::-1])
    assert np.allclose(np.hypot(xs, ys), 0.5, atol=0.05)   # the arc at 0.5 m stays, nothing at 0.3 m
    assert len(xs) > 5


def test_marks_no_sensor_renews_decay_but_renewed_marks_and_the_map_stay():
    grid = _open_field()
    col, row = grid.world_to_cell(-1.0, 0.0)
    grid.data[row, col] = 100
    cm = _costmap(grid, mark_decay_time=4.0)
    surface = np.radians([-1.0, 0.0, 1.0])
    cm.mark_and_clear_scan(0.0, 0.0, surface, [0.7, 0.7, 0.7], 0.05, 5.0, stamp=10.0)
    cm.mark_and_clear_range(0.0, 0.0, math.pi / 2, math.radians(30), 0.5, 0.16, 6.0, stamp=10.0)
    cm.update(now=13.9)
    assert cm.cost_at(0.7, 0.0)[()] == LETHAL and cm.cost_at(0.0, 0.5)[()] >= INSCRIBED
    cm.mark_and_clear_scan(0.0, 0.0, surface, [0.7, 0.7, 0.7], 0.05, 5.0, stamp=12.0)  # seen again
    cm.update(now=14.5)
    assert cm.cost_at(0.7, 0.0)[()] == LETHAL           # renewed at 12: kept
    assert cm.cost_at(0.0, 0.5)[()] < INSCRIBED         # the echo nobody saw again since 10: dropped
    cm.update(now=100.0)
    assert cm.cost_at(0.7, 0.0)[()] < INSCRIBED
    assert cm.cost_at(-1.0, 0.0)[()] == LETHAL          # the map's obstacle never decays


def test_marks_without_a_stamp_or_decay_time_stay_until_cleared():
    cm = _costmap(mark_decay_time=4.0)
    cm.mark_points(np.array([0.525]), np.array([0.525]))        # the bumper: no stamp
    decaying_off = _costmap()
    decaying_off.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.8, 0.16, 6.0, stamp=1.0)
    cm.mark_and_clear_range(0.0, 0.0, 0.0, math.radians(30), 0.8, 0.16, 6.0, stamp=1.0)
    cm.mark_points(np.array([0.8]), np.array([0.0]))            # the bumper where an echo was
    cm.update(now=1000.0)
    decaying_off.update(now=1000.0)
    assert cm.cost_at(0.525, 0.525)[()] == LETHAL
    assert cm.cost_at(0.8, 0.0)[()] == LETHAL
    assert decaying_off.cost_at(0.8, 0.0)[()] == LETHAL


def test_rolling_window_carries_the_marks_age_along():
    params = CostmapParams(rolling_window=True, width=2.0, height=2.0, static_map=False, mark_decay_time=4.0)
    cm = Costmap(params, Footprint.circle(0.2))
    cm.update_origin(0.0, 0.0)
    cm.mark_and_clear_range(0.0, 0.0, math.pi / 2, math.radians(30), 0.6, 0.16, 6.0, stamp=5.0)
    cm.update_origin(0.3, 0.2)
    cm.update(now=8.0)
    assert cm.cost_at(0.0, 0.6)[()] == LETHAL
    cm.update(now=9.5)
    assert cm.cost_at(0.0, 0.6)[()] < INSCRIBED


def test_rolling_window_follows_robot_and_keeps_obstacles():
    params = CostmapParams(rolling_window=True, width=2.0, height=2.0, static_map=False)
    cm = Costmap(params, Footprint.circle(0.2))
    cm.update_origin(0.0, 0.0)
    cm.mark_points(np.array([0.525]), np.array([0.525]))
    cm.update()
    assert cm.cost_at(0.525, 0.525)[()] == LETHAL
    cm.update_origin(0.6, 0.3)
    cm.update()
    assert cm.origin == pytest.approx((-0.4, -0.7))
    assert cm.cost_at(0.525, 0.525)[()] == LETHAL           # kept, in its world position
    assert cm.cost_at(-1.0, 0.0)[()] == NO_INFORMATION  # left the window
    cm.update_origin(5.0, 5.0)
    cm.update()
    assert not (cm.costs == LETHAL).any()


def test_rolling_window_reads_static_map_around_robot():
    grid = _open_field(200, 200, (0.0, 0.0))
    grid.data[100:102, 150:152] = 100   # around (7.5, 5.0)
    params = CostmapParams(rolling_window=True, width=2.0, height=2.0)
    cm = Costmap(params, Footprint.circle(0.2), grid)
    cm.update_origin(1.0, 1.0)
    cm.update()
    assert not (cm.costs == LETHAL).any()
    cm.update_origin(7.0, 5.0)
    cm.update()
    assert cm.cost_at(7.52, 5.02)[()] == LETHAL


def test_conservative_clear_keeps_obstacles_near_robot():
    cm = _costmap()
    cm.mark_points(np.array([0.5, 1.5]), np.array([0.0, 0.0]))
    cm.clear_obstacles(around=(0.0, 0.0), keep_within=1.0)
    cm.update()
    assert cm.cost_at(0.5, 0.0)[()] == LETHAL
    assert cm.cost_at(1.5, 0.0)[()] == 0


def test_footprint_collision_check():
    cm = _costmap()
    cm.mark_points(np.array([0.5]), np.array([0.0]))
    cm.update()
    assert cm.footprint_collides([[0.4, 0.0, 0.0]])[0]
    assert not cm.footprint_collides([[-0.3, 0.0, 0.0]])[0]


def test_published_values_follow_costmap_2d_translation():
    cm = _costmap()
    cm.mark_points(np.array([0.0]), np.array([0.0]))
    cm.update()
    grid = cm.to_occupancy_map()
    values = set(np.unique(grid.data).tolist())
    assert 100 in values and 99 in values and 0 in values
    assert max(values) == 100 and min(values) >= 0


def _keepout_square(x0, y0, x1, y1, resolution=0.1, extent=(-2.0, -2.0, 4.0, 4.0)):
    """A keepout mask (its own grid, coarser than the costmap's) closing [x0, x1] x [y0, y1]."""
    ox, oy, w, h = extent
    mask = OccupancyMap.empty(int(w / resolution), int(h / resolution), resolution, (ox, oy, 0.0), value=0)
    cols = np.arange(mask.width)
    rows = np.arange(mask.height)
    cx = ox + (cols + 0.5) * resolution
    cy = oy + (rows + 0.5) * resolution
    mask.data[np.ix_((cy >= y0) & (cy <= y1), (cx >= x0) & (cx <= x1))] = 100
    return mask


def test_keepout_closes_cells_to_the_centre_but_is_no_obstacle():
    cm = _costmap()
    cm.set_keepout(_keepout_square(0.5, 0.5, 1.0, 1.0))
    cm.update()
    assert cm.cost_at(0.75, 0.75)[()] == INSCRIBED
    assert cm.cost_at(0.25, 0.75)[()] == 0              # no inflation around it
    assert not (cm.costs == LETHAL).any()
    assert not cm.footprint_collides([[0.75, 0.75, 0.0]])[0]


def test_keepout_survives_clearing_and_closes_unknown_cells():
    grid = _open_field()
    grid.data[50:56, 50:56] = -1                        # unknown around (0.65, 0.65)
    cm = _costmap(grid, track_unknown_space=True)
    cm.set_keepout(_keepout_square(0.5, 0.5, 1.0, 1.0))
    cm.clear_obstacles()
    cm.update()
    assert cm.cost_at(0.62, 0.62)[()] == INSCRIBED
    assert cm.static_only().cost_at(0.75, 0.75)[()] == INSCRIBED


def test_keepout_threshold_and_cells_off_the_mask():
    mask = _keepout_square(0.5, 0.5, 1.0, 1.0, extent=(0.0, 0.0, 1.5, 1.5))
    mask.data[mask.data == 100] = 40
    mask.data[0, 0] = -1
    low = _costmap(keepout_threshold=40)
    low.set_keepout(mask)
    low.update()
    assert low.cost_at(0.75, 0.75)[()] == INSCRIBED
    assert low.cost_at(0.05, 0.05)[()] == 0             # unknown mask cell: not kept out
    assert low.cost_at(-1.0, -1.0)[()] == 0             # off the mask: not kept out
    high = _costmap()
    high.set_keepout(mask)
    high.update()
    assert high.cost_at(0.75, 0.75)[()] == 0


def test_rolling_window_resamples_the_keepout_as_it_moves():
    params = CostmapParams(rolling_window=True, width=2.0, height=2.0, static_map=False)
    cm = Costmap(params, Footprint.circle(0.2))
    cm.set_keepout(_keepout_square(2.5, 2.5, 3.0, 3.0, extent=(-2.0, -2.0, 8.0, 8.0)))
    cm.update_origin(0.0, 0.0)
    cm.update()
    assert not (cm.costs == INSCRIBED).any()
    cm.update_origin(2.5, 2.5)
    cm.update()
    assert cm.cost_at(2.75, 2.75)[()] == INSCRIBED
    cm.set_keepout(None)
    cm.update()
    assert not (cm.costs == INSCRIBED).any()
