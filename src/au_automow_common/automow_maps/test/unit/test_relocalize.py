"""Corners put where the saved map says the robot stood: a corner's scan matched against the map."""
import math

import numpy as np
import pytest

from automow_maps.recording import Recorder, anchor_to
from automow_maps.relocalize import PoseRefiner, RefineParams, scan_endpoints

RES = 0.05


def _walls(*, east=True, north=True):
    """A 6 x 6 m grid with a wall along x = 5.025 and one along y = 5.025 (cell centres)."""
    grid = np.zeros((120, 120), dtype=np.int8)
    if east:
        grid[:, 100] = 100
    if north:
        grid[100, :] = 100
    return grid


def _scan_of(grid, pose, rng, n=360, noise=0.01, max_range=4.0):
    """Endpoints (base frame) a laser at ``pose`` sees: rays cast through the grid."""
    rows, cols = np.nonzero(grid >= 65)
    cells = np.c_[(cols + 0.5) * RES, (rows + 0.5) * RES]
    points = []
    for a in np.linspace(-math.pi, math.pi, n, endpoint=False):
        d = np.array([math.cos(pose[2] + a), math.sin(pose[2] + a)])
        rel = cells - pose[:2]
        along = rel @ d
        across = np.abs(rel @ np.array([-d[1], d[0]]))
        hit = (along > 0) & (along < max_range) & (across < RES / 2)
        if hit.any():
            r = along[hit].min() + rng.normal(0, noise)
            points.append((r * math.cos(a), r * math.sin(a)))
    return np.array(points)


def test_a_corner_scan_finds_where_the_map_puts_the_robot():
    rng = np.random.default_rng(4)
    grid = _walls()
    truth = np.array([3.6, 3.7, math.radians(20.0)])
    points = _scan_of(grid, truth, rng)
    refiner = PoseRefiner(grid, RES, (0.0, 0.0))
    start = (truth[0] - 0.15, truth[1] + 0.1, truth[2] - math.radians(1.5))   # SLAM's pose, off
    pose, how = refiner.refine(start, points)
    assert how.accepted and how.score_after > how.score_before + 0.3
    assert how.shift == pytest.approx(math.hypot(pose[0] - start[0], pose[1] - start[1]))
    assert math.hypot(pose[0] - truth[0], pose[1] - truth[1]) < 0.03
    assert abs(math.remainder(pose[2] - truth[2], 2 * math.pi)) < math.radians(0.6)


def test_along_a_lone_wall_the_pose_only_moves_across_it():
    rng = np.random.default_rng(5)
    grid = _walls(north=False)                      # x is fixed by the east wall, y by nothing
    truth = np.array([3.6, 3.0, 0.0])
    points = _scan_of(grid, truth, rng)
    refiner = PoseRefiner(grid, RES, (0.0, 0.0))
    pose, how = refiner.refine((3.45, 3.1, 0.0), points)
    assert how.accepted
    assert abs(pose[0] - truth[0]) < 0.03            # across the wall: corrected
    assert abs(pose[1] - 3.1) < 0.03                 # along it: where SLAM had it


def test_a_scan_that_sees_no_wall_keeps_the_pose():
    refiner = PoseRefiner(_walls(east=False, north=False), RES, (0.0, 0.0))
    points = np.c_[np.linspace(-1, 1, 50), np.full(50, 1.0)]
    pose, how = refiner.refine((2.0, 2.0, 0.1), points)
    assert pose == (2.0, 2.0, 0.1) and not how.accepted
    # and too few endpoints to judge a fit by
    refiner = PoseRefiner(_walls(), RES, (0.0, 0.0))
    pose, how = refiner.refine((2.0, 2.0, 0.1), points[:RefineParams().min_points - 1])
    assert pose == (2.0, 2.0, 0.1) and not how.accepted


def test_reanchor_moves_a_corner_with_its_refined_pose():
    rec = Recorder()
    points = np.zeros((40, 2))
    rec.add_corner(2.0, 1.0, anchor_to((1.0, 1.0, 0.0), 2.0, 1.0, stamp=10.0, points=points))
    rec.add_corner(5.0, 1.0, anchor_to((4.0, 1.0, 0.0), 5.0, 1.0, stamp=20.0))   # no scan kept
    seen = []

    def refine(pose, pts):
        seen.append((pose, pts))
        return (pose[0] + 0.1, pose[1] - 0.2, pose[2])

    moved = rec.reanchor({10.0: (1.0, 1.0, 0.0), 20.0: (4.0, 1.5, 0.0)}, refine=refine)
    assert [(round(x, 6), round(y, 6)) for x, y in rec.polygons[0].corners] == [(2.1, 0.8), (5.0, 1.5)]
    assert moved == pytest.approx([math.hypot(0.1, 0.2), 0.5])
    assert len(seen) == 1 and seen[0][1] is points


def test_scan_endpoints_skip_rays_without_a_return_and_apply_the_laser_pose():
    ranges = [1.0, float("inf"), float("nan"), 0.0, 4.0, 2.0]
    pts = scan_endpoints(ranges, 0.0, math.pi / 2, 0.05, 4.0, (0.1, 0.0, math.pi))
    # rays at 0 and 5 pi / 2 (= pi / 2) hit; the laser faces backwards 0.1 m ahead of base_link
    assert pts == pytest.approx(np.array([[-0.9, 0.0], [0.1, -2.0]]), abs=1e-9)
