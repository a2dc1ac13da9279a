"""Laser measurement models of amcl, vectorised over particles x beams.

* ``likelihood_field``: each beam end point is scored by its distance ``d`` to the nearest
  occupied cell (a distance transform computed once per map with scipy.ndimage, capped at
  ``laser_likelihood_max_dist``): ``pz = z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max``;
  the particle's weight is ``1 + sum(pz^3)`` as in amcl (a tempered score that keeps one bad beam
  from vetoing a pose).
* ``likelihood_field_prob``: the same ``pz`` multiplied over beams, ``exp(sum(log pz) / T)``
  with ``T`` = ``laser_likelihood_temperature`` (1: amcl's plain product). Neighbouring beams of
  one sweep hit the same wall and share its errors; as if independent, 60 of them make the
  weights so sharp that the first scan of a global localization leaves a single (often wrong)
  pose. ``T`` > 1 counts T beams as one measurement.
* ``beam``: each beam is ray cast in the map from the particle (free cells only, as amcl's
  map_calc_range) and scored with the z_hit / z_short / z_max / z_rand mixture; weight
  ``1 + sum(pz^3)`` as in amcl.

Max-range readings carry no end point: the likelihood field models drop them, the beam model
scores them with z_max.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass(frozen=True)
class Beams:
    """The beams used in one update: ranges (m) and bearings (rad) in the laser frame, and the
    range that counts as a max-range reading."""

    ranges: np.ndarray
    bearings: np.ndarray
    range_max: float


def select_beams(ranges, angle_min, angle_increment, range_min, range_max, max_beams, keep_max_range):
    """Drop invalid beams (NaN, shorter than range_min, longer than range_max; max-range readings
    too unless ``keep_max_range``), then take ``max_beams`` evenly spaced over the valid ones.
    ``+inf`` is a max-range reading (REP 117)."""
    ranges = np.asarray(ranges, dtype=float)
    bearings = angle_min + angle_increment * np.arange(len(ranges))
    ranges = np.where(np.isposinf(ranges), range_max, ranges)
    valid = np.isfinite(ranges) & (ranges >= range_min) & (ranges <= range_max)
    if not keep_max_range:
        valid &= ranges < range_max
    index = np.flatnonzero(valid)
    if len(index) > max_beams:
        index = index[np.unique(np.round(np.linspace(0, len(index) - 1, max_beams)).astype(int))]
    return Beams(np.minimum(ranges[index], range_max), bearings[index], float(range_max))


class LaserModel:
    """Scores particle poses against a scan in one map. ``laser_pose`` is the laser's pose
    (x, y, yaw) in the base frame."""

    def __init__(self, grid, params):
        self.grid = grid
        self.model = params.laser_model_type
        self.z_hit, self.z_short = params.laser_z_hit, params.laser_z_short
        self.z_max, self.z_rand = params.laser_z_max, params.laser_z_rand
        self.sigma_hit, self.lambda_short = params.laser_sigma_hit, params.laser_lambda_short
        self.max_dist = params.laser_likelihood_max_dist
        self.temperature = params.laser_likelihood_temperature
        self.occupied = grid.occupied()
        self.free = grid.free()
        self.distance = self._distance_field()
        self._tables_for = None

    def _distance_field(self):
        """Metres from each cell to the nearest occupied cell, capped at max_dist."""
        if not self.occupied.any():
            return np.full(self.occupied.shape, self.max_dist)
        dist = ndimage.distance_transform_edt(~self.occupied) * self.grid.resolution
        return np.minimum(dist, self.max_dist)

    def _grid_frame(self, poses):
        """Particle poses in the grid's unrotated frame (origin at cell (0, 0)'s corner)."""
        ox, oy, oyaw = self.grid.origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        dx, dy = poses[:, 0] - ox, poses[:, 1] - oy
        return c * dx + s * dy, -s * dx + c * dy, poses[:, 2] - oyaw

    def _laser_poses(self, poses, laser_pose):
        gx, gy, gyaw = self._grid_frame(poses)
        lx, ly, lyaw = laser_pose
        c, s = np.cos(gyaw), np.sin(gyaw)
        return gx + c * lx - s * ly, gy + s * lx + c * ly, gyaw + lyaw

    def weights(self, poses, beams, laser_pose):
        """Measurement likelihood p(z | x) for each particle (N,), before normalisation."""
        if len(beams.ranges) == 0:
            return np.ones(len(poses))
        if self.model == "beam":
            pz = self._beam_pz(poses, beams, laser_pose)
            return 1.0 + (pz ** 3).sum(axis=1)
        if self.model == "likelihood_field_prob":
            return np.exp(self._field_lookup(poses, beams, laser_pose, "log").sum(axis=1) / self.temperature)
        return 1.0 + self._field_lookup(poses, beams, laser_pose, "cube").sum(axis=1)

    def _field_tables(self, range_max):
        """pz, log pz and pz^3 of every cell for end points there, padded by one cell of the
        max-distance value (end points off the grid); cached per range_max."""
        if self._tables_for != range_max:
            pz = self.z_hit * np.exp(-(self.distance ** 2) / (2.0 * self.sigma_hit ** 2)) + self.z_rand / range_max
            outside = self.z_hit * math.exp(-(self.max_dist ** 2) / (2.0 * self.sigma_hit ** 2)) + self.z_rand / range_max
            pz = np.pad(pz, 1, constant_values=outside)
            self._tables = {"pz": pz.ravel(), "log": np.log(pz).ravel(), "cube": (pz ** 3).ravel()}
            self._tables_for = range_max
        return self._tables

    def _field_lookup(self, poses, beams, laser_pose, kind):
        """Table value (pz, log or cube) at every beam end point: N x B. The end point of beam b
        from a particle at yaw t is laser + r_b (cos(t + a_b), sin(t + a_b)); expanding the sum
        of angles needs the trigonometry of N yaws and B bearings instead of N x B angles."""
        table = self._field_tables(beams.range_max)[kind]
        inv = 1.0 / self.grid.resolution
        lx, ly, lyaw = self._laser_poses(poses, laser_pose)
        c, s = np.cos(lyaw)[:, None], np.sin(lyaw)[:, None]
        rc = (beams.ranges * np.cos(beams.bearings) * inv)[None, :]
        rs = (beams.ranges * np.sin(beams.bearings) * inv)[None, :]
        rows, cols = self.distance.shape
        # +1: the padding cell; clipping sends every point off the grid to the padding
        col = np.clip((lx * inv + 1.0)[:, None] + c * rc - s * rs, 0.0, cols + 1.0).astype(np.intp)
        row = np.clip((ly * inv + 1.0)[:, None] + s * rc + c * rs, 0.0, rows + 1.0).astype(np.intp)
        return table.take(row * (cols + 2) + col)

    def scan_fit(self, pose, beams, laser_pose, within):
        """How well a scan fits the map at one ``pose``: (end points, end points within
        ``within`` m of an occupied cell). Max-range readings have no end point and do not
        count. A robot that is where it thinks has most end points on mapped obstacles; one
        that is lost, few, whatever the particles' weights say (they are only relative)."""
        hits = beams.ranges < beams.range_max
        if not hits.any():
            return 0, 0
        ends = Beams(beams.ranges[hits], beams.bearings[hits], beams.range_max)
        lx, ly, lyaw = self._laser_poses(np.asarray(pose, dtype=float).reshape(1, 3), laser_pose)
        angle = lyaw[0] + ends.bearings
        gx, gy = lx[0] + ends.ranges * np.cos(angle), ly[0] + ends.ranges * np.sin(angle)
        distance = self.lookup(self.distance, gx, gy, self.max_dist)
        return int(hits.sum()), int((distance <= within).sum())

    def _field_pz(self, poses, beams, laser_pose):
        return self._field_lookup(poses, beams, laser_pose, "pz")

    def lookup(self, raster, gx, gy, outside):
        """raster[row, col] at grid-frame points, ``outside`` where they fall off the grid."""
        res = self.grid.resolution
        col = np.floor(gx / res).astype(np.int64)
        row = np.floor(gy / res).astype(np.int64)
        rows, cols = raster.shape
        inside = (col >= 0) & (col < cols) & (row >= 0) & (row < rows)
        out = np.full(gx.shape, outside, dtype=raster.dtype)
        out[inside] = raster[row[inside], col[inside]]
        return out

    def ray_cast(self, lx, ly, angle, range_max):
        """Distance along each ray (arrays of one shape, grid frame) to the first cell that is not
        known free, or range_max. Marches all rays together in steps of one cell."""
        res = self.grid.resolution
        steps = int(math.ceil(range_max / res))
        c, s = np.cos(angle).ravel(), np.sin(angle).ravel()
        x0, y0 = np.broadcast_to(lx, angle.shape).ravel(), np.broadcast_to(ly, angle.shape).ravel()
        result = np.full(c.shape, range_max)
        active = np.arange(c.size)
        for k in range(steps + 1):
            if active.size == 0:
                break
            d = k * res
            blocked = ~self.lookup(self.free, x0[active] + d * c[active], y0[active] + d * s[active], False)
            result[active[blocked]] = min(d, range_max)
            active = active[~blocked]
        return result.reshape(angle.shape)

    def _beam_pz(self, poses, beams, laser_pose):
        lx, ly, lyaw = self._laser_poses(poses, laser_pose)
        angle = lyaw[:, None] + beams.bearings[None, :]
        expected = self.ray_cast(lx[:, None], ly[:, None], angle, beams.range_max)
        obs = np.broadcast_to(beams.ranges[None, :], expected.shape)
        z = obs - expected
        pz = self.z_hit * np.exp(-(z * z) / (2.0 * self.sigma_hit ** 2))
        pz = pz + np.where(z < 0.0, self.z_short * self.lambda_short * np.exp(-self.lambda_short * obs), 0.0)
        pz = pz + np.where(obs >= beams.range_max, self.z_max, 0.0)
        pz = pz + np.where(obs < beams.range_max, self.z_rand / beams.range_max, 0.0)
        return pz
