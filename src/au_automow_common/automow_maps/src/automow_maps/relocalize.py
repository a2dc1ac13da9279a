"""Corners put where the saved map says the robot stood (no ROS).

A corner is pressed while SLAM maps. ``Recorder.reanchor`` puts it beside the pose SLAM's final
trajectory gives the scan taken there, but a particle filter never revises its past: the map
round an early corner is mostly drawn from later scans (the way back, after a loop closure),
and the trajectory's early pose can lie 0.1-0.2 m off what that map shows (the demo's corners:
0.05-0.23 m from where amcl, localizing in the saved map, put the robot at the same spot). The
robot mows by amcl in that map, so a corner belongs where the map puts it: the scan taken at the
corner is matched against the saved map round the trajectory's pose, and the corner follows the
match when the match is clearly better (``PoseRefiner``)::

    >>> import numpy as np
    >>> grid = np.zeros((80, 80), dtype=np.int8); grid[:, 60] = 100; grid[60, :] = 100  # two walls
    >>> refiner = PoseRefiner(grid, resolution=0.05, origin=(0.0, 0.0))
    >>> wall_x = np.c_[np.full(20, 1.8), np.linspace(-0.5, 0.5, 20)]      # seen 1.8 m ahead ...
    >>> wall_y = np.c_[np.linspace(-0.5, 0.5, 20), np.full(20, 1.8)]      # ... and 1.8 m left
    >>> pose, _ = refiner.refine((1.1, 1.15, 0.0), np.vstack([wall_x, wall_y]))
    >>> [round(v, 3) for v in pose[:2]]   # truly at (1.225, 1.225): the walls at x = y = 3.025
    [1.225, 1.225]
"""
import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np
from scipy.ndimage import distance_transform_edt, map_coordinates


@dataclass(frozen=True)
class RefineParams:
    """``field_mapper``'s ~relocalize_* parameters (README table)."""

    search: float = 0.25                # [m] the match is sought this far round the trajectory's pose
    search_yaw: float = math.radians(3.0)
    step: float = 0.025                 # [m] grid of the search
    step_yaw: float = math.radians(0.5)
    sigma: float = 0.05                 # [m] an endpoint this far from a wall scores exp(-1/2)
    min_score: float = 0.3              # the match's mean endpoint score must reach this ...
    min_gain: float = 0.05              # ... and beat the trajectory pose's by this
    min_points: int = 30                # fewer scan endpoints: no match
    distance_cost: float = 0.1          # [score / m] tie-breaker toward the trajectory's pose along walls


@dataclass(frozen=True)
class Refinement:
    score_before: float     # mean endpoint score at the pose given
    score_after: float      # ... at the best match
    points: int
    accepted: bool          # the pose returned is the match
    shift: float = 0.0      # [m] from the pose given to the best match (accepted or not)


class PoseRefiner:
    """Matches base-frame scan endpoints against an occupancy grid (row-major, rows along y,
    cells >= ``occupied_threshold`` are walls) by an exhaustive search round a pose."""

    def __init__(self, grid, resolution, origin, occupied_threshold=65, params: RefineParams = RefineParams()):
        grid = np.asarray(grid)
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        self.params = params
        occupied = grid >= occupied_threshold
        clip = 4.0 * params.sigma
        if occupied.any():
            self.distance = np.minimum(distance_transform_edt(~occupied) * self.resolution, clip)
        else:
            self.distance = np.full(grid.shape, clip)

    def scores(self, poses, points):
        """Mean endpoint score exp(-d^2 / 2 sigma^2) of ``points`` (N, 2, base frame) at each of
        the ``poses`` (K, 3)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
        xs = poses[:, 0:1] + c * points[:, 0] - s * points[:, 1]
        ys = poses[:, 1:2] + s * points[:, 0] + c * points[:, 1]
        cols = (xs - self.origin[0]) / self.resolution - 0.5
        rows = (ys - self.origin[1]) / self.resolution - 0.5
        d = map_coordinates(self.distance, [rows.ravel(), cols.ravel()], order=1, mode="nearest").reshape(xs.shape)
        return np.exp(-0.5 * (d / self.params.sigma) ** 2).mean(axis=1)

    def refine(self, pose, points) -> Tuple[Tuple[float, float, float], Refinement]:
        """The pose within the search window where ``points`` fit the map best, or ``pose`` itself
        if the fit is poor or not clearly better; and how the match went."""
        p = self.params
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        pose = tuple(float(v) for v in pose)
        if len(points) < p.min_points:
            return pose, Refinement(0.0, 0.0, len(points), False)
        before = float(self.scores([pose], points)[0])
        n = int(round(p.search / p.step))
        m = int(round(p.search_yaw / p.step_yaw))
        offsets = np.arange(-n, n + 1) * p.step
        dx, dy = np.meshgrid(offsets, offsets)
        dx, dy = dx.ravel(), dy.ravel()
        best_value, best = -np.inf, (pose, before)
        for dyaw in np.arange(-m, m + 1) * p.step_yaw:
            candidates = np.c_[pose[0] + dx, pose[1] + dy, np.full(dx.size, pose[2] + dyaw)]
            score = self.scores(candidates, points)
            value = score - p.distance_cost * np.hypot(dx, dy)
            i = int(np.argmax(value))
            if value[i] > best_value:
                best_value = value[i]
                best = ((float(candidates[i, 0]), float(candidates[i, 1]), _wrap(candidates[i, 2])), float(score[i]))
        (matched, after) = best
        accepted = after >= p.min_score and after >= before + p.min_gain
        shift = math.hypot(matched[0] - pose[0], matched[1] - pose[1])
        return (matched if accepted else pose), Refinement(before, after, len(points), accepted, shift)


def scan_endpoints(ranges, angle_min, angle_increment, range_min, range_max, laser_pose) -> np.ndarray:
    """Endpoints (N, 2) in base_link of a LaserScan's returns (no 0, inf, NaN or max-range rays),
    ``laser_pose`` the laser's (x, y, yaw) in base_link."""
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(r.size)
    with np.errstate(invalid="ignore"):
        hit = np.isfinite(r) & (r >= max(range_min, 1e-6)) & (r < range_max)
    lx, ly, lyaw = laser_pose
    a = angles[hit] + lyaw
    return np.c_[lx + r[hit] * np.cos(a), ly + r[hit] * np.sin(a)]


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))

