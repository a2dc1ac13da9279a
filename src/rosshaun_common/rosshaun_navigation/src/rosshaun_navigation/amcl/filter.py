"""Augmented MCL (Thrun et al. 2005, the thesis's Listing 3.1) with KLD-sampling, as amcl runs it.

One filter update (``AugmentedMcl.update``), once the robot has moved ``update_min_d`` or turned
``update_min_a`` since the last one (or when forced):

1. sample the odometry motion model for every particle (``motion.sample_motion``);
2. weight every particle by the laser model p(z | x) (``sensor.LaserModel``), times the Gaussian
   likelihood of a recent absolute fix if there is one;
3. ``w_avg`` = the particles' average measurement likelihood (weighted by their prior weights, so
   it equals Listing 3.1's (1/M) sum w when the weights are uniform); for
   ``likelihood_field_prob``, whose product over beams spans hundreds of orders of magnitude
   between scans with different beam counts, its n-th root (n beams), the per-beam likelihood;
   ``w_slow += alpha_slow (w_avg - w_slow)``, ``w_fast += alpha_fast (w_avg - w_fast)``;
4. every ``resample_interval`` updates, resample: each new particle is, with probability
   ``max(0, 1 - w_fast / w_slow)``, a random pose (uniform over free map cells, or around a
   recent absolute fix), else drawn from the old set in proportion to weight; KLD-sampling stops
   drawing once the count exceeds the bound for the histogram bins filled so far;
5. estimate: the heaviest cluster's mean and covariance.

w_slow and w_fast start at the first w_avg (Listing 3.1's zero start would divide by zero) and
are not reset after an injection (Listing 3.1; amcl resets them).
"""
import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from .cluster import clusters
from .kld import kld_sample_count
from .motion import angle_diff, odometry_delta, sample_motion
from .sensor import LaserModel


@dataclass(frozen=True)
class AbsoluteFix:
    """A pose fix in the global frame (e.g. RTK-GNSS): mean (x, y, yaw) and 3 x 3 covariance;
    a yaw variance >= 1 rad^2 (or not finite) means the fix carries no heading."""

    x: float
    y: float
    yaw: float
    covariance: np.ndarray
    stamp: float

    @property
    def has_heading(self):
        var = self.covariance[2, 2]
        return bool(np.isfinite(var) and var < 1.0)


@dataclass(frozen=True)
class PoseJump:
    distance: float
    angle: float
    cause: str


@dataclass
class UpdateReport:
    """What one call of ``update`` did (for logging, the node and the benchmark)."""

    updated: bool = False
    resampled: bool = False
    injected: int = 0
    injection_probability: float = 0.0
    w_avg: float = 0.0
    w_slow: float = 0.0
    w_fast: float = 0.0
    particles: int = 0
    jump: Optional[PoseJump] = None
    used_fix: bool = False
    causes: list = field(default_factory=list)


def compose(a, b):
    """Pose a (x, y, yaw) followed by relative pose b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], float(angle_diff(a[2] + b[2], 0.0))])


def relative(a, b):
    """Pose of b in the frame of a."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, float(angle_diff(b[2] - a[2], 0.0))])


class LostDetector:
    """Scans that do not fit the map at the published estimate (``LaserModel.scan_fit``): after
    ``scans`` of them in a row ``feed`` says to spread the particles, then counts afresh. A scan
    with fewer than ``min_points`` end points (open lawn) says nothing either way. amcl's own
    recovery (``recovery_alpha_*``) throws random particles over the whole map when the weights
    drop; on a small lawn of look-alike fences that threw the estimate across the lawn, and a
    cloud that jumped beside a tree keeps high relative weights while metres off."""

    def __init__(self, min_fit: float, scans: int, min_points: int):
        self.min_fit, self.scans, self.min_points = float(min_fit), int(scans), int(min_points)
        self.misses = 0

    def feed(self, points: int, fitting: int) -> bool:
        if self.min_fit <= 0.0 or points < self.min_points:
            return False
        if fitting >= self.min_fit * points:
            self.misses = 0
            return False
        self.misses += 1
        if self.misses >= self.scans:
            self.misses = 0
            return True
        return False


class AugmentedMcl:
    """The particle filter. ``rng`` is a ``numpy.random.Generator`` (seed it to repeat a run)."""

    def __init__(self, params, grid, rng):
        self.params = params
        self.rng = rng
        self.w_slow = 0.0
        self.w_fast = 0.0
        self.poses = np.zeros((0, 3))
        self.weights = np.zeros(0)
        self.odom = None            # odometry pose at the last filter update
        self.resample_count = 0
        self.estimate = None        # heaviest Cluster
        self.all_clusters = []
        self.fix = None             # latest AbsoluteFix
        self.fix_used = True
        self._pending_causes = []
        self._estimate_odom = None
        self.lost = LostDetector(params.lost_fit, params.lost_scans, params.scan_fit_min_points)
        self.set_map(grid)

    # --- map and initialisation ----------------------------------------------------------

    def set_map(self, grid):
        self.grid = grid
        self.laser = LaserModel(grid, self.params)
        rows, cols = np.nonzero(grid.free())
        if rows.size == 0:
            raise ValueError("map has no free cells: cannot place particles")
        self._free_rows, self._free_cols = rows, cols
        self._pending_causes.append("new map")

    def init_gaussian(self, mean, covariance, cause="initial pose"):
        """max_particles particles around ``mean`` (x, y, yaw) with 3 x 3 ``covariance``; returns
        the PoseJump this causes, if any."""
        cov = np.array(covariance, dtype=float)
        cov = 0.5 * (cov + cov.T) + 1e-12 * np.eye(3)
        n = self.params.max_particles
        poses = self.rng.multivariate_normal(np.asarray(mean, dtype=float), cov, size=n, method="cholesky")
        poses[:, 2] = angle_diff(poses[:, 2], 0.0)
        return self._reset(poses, cause)

    def spread_around_estimate(self, std_xy, std_a, cause="lost"):
        """max_particles particles round the current estimate (a local re-localization)."""
        if self.estimate is None:
            return None
        return self.init_gaussian(self.estimate.mean, np.diag([std_xy ** 2, std_xy ** 2, std_a ** 2]), cause)

    def init_uniform(self, cause="global localization"):
        """max_particles particles spread uniformly over the map's free cells (amcl's
        global_localization)."""
        return self._reset(self.uniform_poses(self.params.max_particles), cause)

    def _reset(self, poses, cause):
        self.poses = poses
        self.weights = np.full(len(poses), 1.0 / len(poses))
        self.w_slow = self.w_fast = 0.0
        self.resample_count = 0
        self._pending_causes.append(cause)
        return self._update_estimate()

    def uniform_poses(self, n):
        pick = self.rng.integers(0, self._free_rows.size, n)
        col = self._free_cols[pick] + self.rng.random(n) - 0.5
        row = self._free_rows[pick] + self.rng.random(n) - 0.5
        x, y = self.grid.cell_to_world(col, row)
        yaw = self.rng.uniform(-math.pi, math.pi, n)
        return np.column_stack([x, y, yaw])

    def fix_poses(self, fix, n):
        """n poses drawn around an absolute fix (uniform heading when it has none)."""
        cov = fix.covariance[:2, :2] + self.params.absolute_pose_min_std ** 2 * np.eye(2)
        xy = self.rng.multivariate_normal([fix.x, fix.y], cov, size=n, method="cholesky")
        if fix.has_heading:
            yaw = angle_diff(fix.yaw + self.rng.normal(0.0, math.sqrt(fix.covariance[2, 2]), n), 0.0)
        else:
            yaw = self.rng.uniform(-math.pi, math.pi, n)
        return np.column_stack([xy, yaw])

    def recovery_poses(self, n, now):
        fix = self.recent_fix(now)
        return self.fix_poses(fix, n) if fix is not None else self.uniform_poses(n)

    # --- absolute fixes -------------------------------------------------------------------

    def add_fix(self, fix):
        self.fix = fix
        self.fix_used = False

    def recent_fix(self, now):
        if self.fix is None or now - self.fix.stamp > self.params.absolute_pose_timeout:
            return None
        return self.fix

    def fix_likelihood(self, fix):
        """exp(-0.5 * Mahalanobis^2) of each particle w.r.t. the fix (1 at the fix)."""
        cov = fix.covariance[:2, :2] + self.params.absolute_pose_min_std ** 2 * np.eye(2)
        d = self.poses[:, :2] - np.array([fix.x, fix.y])
        m2 = np.einsum("ni,ij,nj->n", d, np.linalg.inv(cov), d)
        if fix.has_heading:
            m2 = m2 + angle_diff(self.poses[:, 2], fix.yaw) ** 2 / max(fix.covariance[2, 2], 1e-6)
        return np.exp(-0.5 * m2)

    # --- the update -----------------------------------------------------------------------

    def needs_update(self, odom_pose):
        if self.odom is None:
            return True
        rot1, trans, rot2 = odometry_delta(self.odom, odom_pose)
        turn = abs(float(angle_diff(odom_pose[2], self.odom[2])))
        return trans >= self.params.update_min_d or turn >= self.params.update_min_a

    def update(self, odom_pose, beams, laser_pose, now=0.0, force=False):
        """Run one filter update if the robot moved enough (or ``force``). ``odom_pose`` is the
        base pose (x, y, yaw) in the odometry frame at the scan's time, ``beams`` from
        ``sensor.select_beams``, ``laser_pose`` the laser's pose in the base frame."""
        report = UpdateReport()
        odom_pose = np.asarray(odom_pose, dtype=float)
        if not (force or self.needs_update(odom_pose)):
            return report
        if self.odom is not None:
            sample_motion(self.poses, self.odom, odom_pose, self.params.odom_alphas, self.rng,
                          self.params.odom_model_type)
        self.odom = odom_pose
        self._sensor_update(beams, laser_pose, now, report)
        self.resample_count += 1
        report.injection_probability = self.injection_probability()
        if self.resample_count % self.params.resample_interval == 0:
            report.injected = self.resample(now)
            report.resampled = True
        report.updated = True
        report.particles = len(self.poses)
        report.w_avg, report.w_slow, report.w_fast = self._w_avg, self.w_slow, self.w_fast
        report.jump = self._update_estimate(report)
        return report

    def _sensor_update(self, beams, laser_pose, now, report):
        p = self.laser.weights(self.poses, beams, laser_pose)
        fix = self.recent_fix(now)
        if fix is not None and not self.fix_used:
            p = p * self.fix_likelihood(fix)
            self.fix_used = True
            report.used_fix = True
        weighted = self.weights * p
        total = weighted.sum()
        self._w_avg = float(total / self.weights.sum())
        if self.params.laser_model_type == "likelihood_field_prob" and len(beams.ranges):
            self._w_avg = self._w_avg ** (1.0 / len(beams.ranges))
        if total > 0.0 and np.isfinite(total):
            self.weights = weighted / total
        else:
            self.weights = np.full(len(self.poses), 1.0 / len(self.poses))
        if len(beams.ranges) or report.used_fix:
            # no valid beam and no fix: nothing was measured, so the averages stay
            self.update_averages(self._w_avg)

    def update_averages(self, w_avg):
        """Listing 3.1 lines 10-11 (the first w_avg initialises both averages)."""
        if self.w_slow == 0.0:
            self.w_slow = w_avg
        else:
            self.w_slow += self.params.recovery_alpha_slow * (w_avg - self.w_slow)
        if self.w_fast == 0.0:
            self.w_fast = w_avg
        else:
            self.w_fast += self.params.recovery_alpha_fast * (w_avg - self.w_fast)

    def injection_probability(self):
        """Listing 3.1 line 13: max(0, 1 - w_fast / w_slow); 0 while recovery is disabled."""
        if self.params.recovery_alpha_slow == 0.0 or self.params.recovery_alpha_fast == 0.0 or self.w_slow <= 0.0:
            return 0.0
        return max(0.0, 1.0 - self.w_fast / self.w_slow)

    def resample(self, now=0.0):
        """Augmented-MCL resampling with KLD-sampling; returns the number of random particles."""
        p = self.params
        m = p.max_particles
        random_draw = self.rng.random(m) < self.injection_probability()
        cumulative = np.cumsum(self.weights)
        picks = np.searchsorted(cumulative, self.rng.random(m) * cumulative[-1], side="right")
        candidates = self.poses[np.minimum(picks, len(self.poses) - 1)].copy()
        n_random = int(random_draw.sum())
        if n_random:
            candidates[random_draw] = self.recovery_poses(n_random, now)
        n = kld_sample_count(candidates, p.kld_err, p.kld_z, p.min_particles, p.max_particles)
        self.poses = candidates[:n]
        self.weights = np.full(n, 1.0 / n)
        injected = int(random_draw[:n].sum())
        if injected:
            source = "around the absolute fix" if self.recent_fix(now) is not None else "uniformly"
            self._pending_causes.append(
                f"recovery: {injected} random particles injected {source} (w_fast/w_slow = {self.w_fast / self.w_slow:.3f})")
        return injected

    def check_fit(self, odom_pose, end_points, beams, laser_pose, now=0.0):
        """How a scan fits the map at the estimate published for it (the last update's pose
        carried on by odometry to ``odom_pose``): (end points, end points on the map's obstacles,
        the UpdateReport of a spread or None). ``end_points``: the scan's beams short of max
        range (``select_beams`` with every beam). After ``lost_scans`` poor fits in a row the
        particles are spread round the estimate and weighed with this scan's ``beams`` at once.
        (0, 0, None) before the first update."""
        if self.odom is None or self.estimate is None:
            return 0, 0, None
        pose = compose(self.estimate.mean, relative(self.odom, np.asarray(odom_pose, dtype=float)))
        points, fitting = self.laser.scan_fit(pose, end_points, laser_pose, self.params.scan_fit_distance)
        if not self.lost.feed(points, fitting):
            return points, fitting, None
        self.spread_around_estimate(self.params.lost_spread_xy, self.params.lost_spread_a)
        return points, fitting, self.update(odom_pose, beams, laser_pose, now, force=True)

    def nomotion_update(self, beams, laser_pose, now=0.0):
        """amcl's request_nomotion_update: a sensor update and resampling without moving."""
        if self.odom is None:
            return UpdateReport()
        return self.update(self.odom, beams, laser_pose, now, force=True)

    # --- estimate -------------------------------------------------------------------------

    @staticmethod
    def _offset(pose, predicted):
        """(distance [m], |heading difference| [rad]) of ``pose`` from the predicted one."""
        return (math.hypot(pose[0] - predicted[0], pose[1] - predicted[1]),
                abs(float(angle_diff(pose[2], predicted[2]))))

    def _is_near(self, pose, predicted):
        """Within the pose jump thresholds of the pose odometry predicts."""
        distance, angle = self._offset(pose, predicted)
        return distance <= self.params.pose_jump_threshold and angle <= self.params.pose_jump_threshold_a

    def _update_estimate(self, report=None):
        previous, previous_odom = self.estimate, self._estimate_odom
        self.all_clusters = clusters(self.poses, self.weights)
        self.estimate = self.all_clusters[0]
        self._estimate_odom = None if self.odom is None else self.odom.copy()
        causes = self._pending_causes
        self._pending_causes = []
        if report is not None and report.used_fix:
            causes.append("absolute fix")
        if previous is None:
            return None
        predicted = previous.mean
        if previous_odom is not None and self.odom is not None:
            predicted = compose(previous.mean, relative(previous_odom, self.odom))
        if len(self.all_clusters) > 1 and self.params.cluster_switch_ratio > 1.0 and not self._is_near(self.estimate.mean, predicted):
            # a cloud split in two (a turn on the spot smeared the scan, the bumper pushed the
            # robot): stay with the cluster where odometry puts the robot unless the other one
            # is clearly heavier, rather than flip to a far one at 0.54 / 0.46
            near = [c for c in self.all_clusters if self._is_near(c.mean, predicted)]
            if near and self.estimate.weight < self.params.cluster_switch_ratio * near[0].weight:
                self.estimate = near[0]
        if self._is_near(self.estimate.mean, predicted):
            return None
        distance, angle = self._offset(self.estimate.mean, predicted)
        if len(self.all_clusters) > 1:
            causes.append(f"{len(self.all_clusters)} competing clusters "
                          f"(weights {', '.join(f'{c.weight:.2f}' for c in self.all_clusters[:3])})")
        if not causes:
            causes.append("measurement update moved the cluster")
        return PoseJump(distance, angle, "; ".join(causes))
