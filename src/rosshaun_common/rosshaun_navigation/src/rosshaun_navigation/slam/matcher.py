"""Scan matching against one particle's map, and the improved proposal (Grisetti et al. 2007).

The map around the scan is turned into a likelihood field: the distance from every cell to the
nearest cell the matcher counts as an obstacle (the Euclidean distance transform, computed from
the few cell offsets inside the kernel: see ``clipped_distance``), interpolated
bilinearly, clipped at the search kernel's radius ``(kernelSize + 0.5) * delta``. Obstacles for
matching are cells hit at least matchMinimumHits times with hits/visits above matchThreshold: a
wall's whole noisy band of cells, not the thinner published map (occ_thresh), whose band thins
unevenly where beams graze the wall or end a little long. For beam endpoints at distances d:

* score (gmapping's): sum of exp(-d^2 / sigma) over endpoints with d inside the kernel;
* log-likelihood: sum of -min(d, kernel)^2 / lsigma, the objective the hill climber maximises
  (it is continuous, so the step-halving search does not stall on the score's plateaus).

The improved proposal is Gaussian: around the matched pose the log-likelihood is approximated by
its Gauss-Newton quadratic (information matrix from the endpoints' distance gradients) and
multiplied with the odometry prediction's Gaussian. gmapping instead fits a Gaussian to samples
in a small fixed neighbourhood of the match (llsamplerange ...), which cannot reach back to the
prediction when the match slid along a direction the scan does not constrain (a long straight
fence): there the product keeps the prediction.
"""
import numpy as np
from scipy.ndimage import distance_transform_edt

from .geometry import compose, transform_points, wrap

# Hill-climbing moves: +-x, +-y (map frame), +-yaw, scaled by (lstep, lstep, astep).
_MOVES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
_MAX_CLIMB_STEPS = 80  # bound on hill-climbing evaluations per particle


_NEIGHBOURHOOD_MAX_KERNEL = 3  # kernels up to this size: minimum over shifted masks, beyond: a full EDT


def clipped_distance(occupied, kernel_size):
    """Distance [cells] from each cell centre to the nearest ``occupied`` one, clipped at
    ``kernel_size + 0.5``; equal to the clipped Euclidean distance transform. Within a small
    kernel only the few cell offsets shorter than the clip can matter, so the minimum over those
    shifted masks costs a fraction of the EDT of the whole window (the matcher builds one field
    per particle and scan)."""
    radius = kernel_size + 0.5
    if kernel_size > _NEIGHBOURHOOD_MAX_KERNEL:
        return np.minimum(distance_transform_edt(~occupied), radius)
    rows, cols = occupied.shape
    dist = np.where(occupied, 0.0, radius)
    k = int(kernel_size)
    offsets = sorted(((dr * dr + dc * dc) ** 0.5, dr, dc) for dr in range(-k, k + 1) for dc in range(-k, k + 1)
                     if 0 < dr * dr + dc * dc < radius * radius)
    for length, dr, dc in offsets:
        # cells whose neighbour at (dr, dc) is occupied are at most ``length`` away
        target = dist[max(-dr, 0):rows - max(dr, 0), max(-dc, 0):cols - max(dc, 0)]
        source = occupied[max(dr, 0):rows - max(-dr, 0), max(dc, 0):cols - max(-dc, 0)]
        np.minimum(target, np.where(source, length, radius), out=target)
    return dist


def inverse3(m):
    """Inverse of a 3x3 matrix by its adjugate (LAPACK's general solver costs far more for 3x3,
    and the filter inverts two per particle and scan)."""
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    adjugate = np.array([[e * i - f * h, c * h - b * i, b * f - c * e],
                         [f * g - d * i, a * i - c * g, c * d - a * f],
                         [d * h - e * g, b * g - a * h, a * e - b * d]])
    return adjugate / (a * adjugate[0, 0] + b * adjugate[1, 0] + c * adjugate[2, 0])


def determinant3(m):
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def cholesky3(m):
    """Lower Cholesky factor of a symmetric positive definite 3x3 matrix."""
    l00 = np.sqrt(m[0, 0])
    l10, l20 = m[1, 0] / l00, m[2, 0] / l00
    l11 = np.sqrt(m[1, 1] - l10 * l10)
    l21 = (m[2, 1] - l20 * l10) / l11
    l22 = np.sqrt(m[2, 2] - l20 * l20 - l21 * l21)
    return np.array([[l00, 0.0, 0.0], [l10, l11, 0.0], [l20, l21, l22]])


class LikelihoodField:
    _PAD = 2  # cells of clip distance around the window, so lookups need no bounds test

    def __init__(self, window, resolution, occ_thresh, kernel_size, min_hits=1):
        self.resolution = resolution
        self.radius = (kernel_size + 0.5) * resolution
        occupied = window.occupied(occ_thresh, min_hits)
        self.has_obstacles = bool(occupied.any())
        pad = self._PAD
        dist = np.full((window.shape[0] + 2 * pad, window.shape[1] + 2 * pad), self.radius)
        if self.has_obstacles:
            dist[pad:-pad, pad:-pad] = clipped_distance(occupied, kernel_size) * resolution
        self.flat = dist.ravel()
        self.rows, self.cols = dist.shape
        # grid coordinate of a point: position / resolution - offset, cell centres at integers
        self.col_offset = window.col0 - pad + 0.5
        self.row_offset = window.row0 - pad + 0.5

    def _cell_corners(self, xs, ys):
        """The four cell-centre distances round each point and its fractions between them
        (in place where it can: this is the scan matcher's hot path)."""
        inv = 1.0 / self.resolution
        gx = xs * inv
        gx -= self.col_offset
        np.maximum(gx, 0.0, out=gx)
        np.minimum(gx, self.cols - 1.001, out=gx)
        gy = ys * inv
        gy -= self.row_offset
        np.maximum(gy, 0.0, out=gy)
        np.minimum(gy, self.rows - 1.001, out=gy)
        x0, y0 = gx.astype(np.int64), gy.astype(np.int64)
        i = y0 * self.cols + x0
        d = self.flat
        return d[i], d[i + 1], d[i + self.cols], d[i + self.cols + 1], gx - x0, gy - y0

    def distances_at(self, xs, ys):
        """Clipped distance to the nearest occupied cell at map-frame points, interpolated
        bilinearly between cell centres; points outside the window get the clip distance."""
        d00, d01, d10, d11, fx, fy = self._cell_corners(xs, ys)
        bottom = d00 + fx * (d01 - d00)
        top = d10 + fx * (d11 - d10)
        return bottom + fy * (top - bottom)

    def distances(self, xy):
        return self.distances_at(xy[..., 0], xy[..., 1])

    def gradients_at(self, xs, ys):
        """(distance, d/dx, d/dy) of the interpolated clipped distance at map-frame points; the
        gradient is zero where the distance is clipped (no obstacle within the kernel)."""
        d00, d01, d10, d11, fx, fy = self._cell_corners(xs, ys)
        bottom = d00 + fx * (d01 - d00)
        top = d10 + fx * (d11 - d10)
        inv = 1.0 / self.resolution
        ddx = ((d01 - d00) + fy * ((d11 - d10) - (d01 - d00))) * inv
        ddy = (top - bottom) * inv
        return bottom + fy * (top - bottom), ddx, ddy


class Matcher:
    def __init__(self, params):
        self.p = params

    def field(self, tilemap, pose, points, margin=0.5):
        world = transform_points(pose, points)
        radius = (self.p.kernelSize + 0.5) * self.p.delta
        window = tilemap.window_around(world[:, 0], world[:, 1], margin + radius + self.p.delta)
        return LikelihoodField(window, self.p.delta, self.p.matchThreshold, self.p.kernelSize, self.p.matchMinimumHits)

    def distances(self, field, poses, points):
        """(K, M) clipped distances of the M ``points`` (base frame) at each of the K ``poses``."""
        poses = np.asarray(poses, dtype=float)
        c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
        px, py = points[:, 0], points[:, 1]
        return field.distances_at(poses[:, 0:1] + (c * px - s * py), poses[:, 1:2] + (s * px + c * py))

    def loglik(self, field, poses, points):
        """Beam log-likelihood of each pose (K,): sum of -d^2 / lsigma."""
        d = self.distances(field, poses, points)
        return np.einsum("ij,ij->i", d, d) * (-1.0 / self.p.lsigma)

    def evaluate(self, field, poses, points):
        """(log_likelihood, score, matched_beams) for each pose in ``poses`` (K, 3)."""
        d = self.distances(field, poses, points)
        near = d < field.radius
        score = np.where(near, np.exp(-d * d / self.p.sigma), 0.0).sum(axis=-1)
        loglik = -(d * d).sum(axis=-1) / self.p.lsigma
        return loglik, score, near.sum(axis=-1)

    def optimize(self, field, pose, points):
        """Hill climbing from ``pose`` with step halving (gmapping's optimize): the best pose and
        its log-likelihood."""
        best = np.asarray(pose, dtype=float)
        best_l = self.loglik(field, best[None], points)[0]
        steps = np.array([self.p.lstep, self.p.lstep, self.p.astep])
        refinements = 0
        for _ in range(_MAX_CLIMB_STEPS):
            candidates = best + _MOVES * steps
            loglik = self.loglik(field, candidates, points)
            i = int(np.argmax(loglik))
            if loglik[i] > best_l:
                best, best_l = candidates[i], loglik[i]
                best[2] = wrap(best[2])
            else:
                refinements += 1
                if refinements > self.p.iterations:
                    break
                steps = steps * 0.5
        return best, best_l

    def information(self, field, pose, points):
        """Gauss-Newton information matrix (3x3, map-frame x, y, yaw) of the beam log-likelihood
        at ``pose``: (2 / lsigma) * sum J^T J over the endpoints, J the gradient of an endpoint's
        distance to the nearest obstacle with respect to the pose. Its small eigenvalues are the
        directions the scan cannot constrain (along a straight fence, or everything on an open
        lawn); endpoints with no obstacle in the kernel add nothing."""
        c, s = np.cos(pose[2]), np.sin(pose[2])
        rx = c * points[:, 0] - s * points[:, 1]
        ry = s * points[:, 0] + c * points[:, 1]
        _, ddx, ddy = field.gradients_at(pose[0] + rx, pose[1] + ry)
        jac = np.column_stack([ddx, ddy, ddy * rx - ddx * ry])
        return (2.0 / self.p.lsigma) * (jac.T @ jac)

    def fused_proposal(self, field, matched, points, predicted, motion_cov):
        """The improved proposal as the product of the scan likelihood, approximated by a
        Gaussian around the ``matched`` pose with the scan's (ogain-smoothed) information, and the
        odometry prediction N(``predicted``, ``motion_cov``): along directions the scan does not
        constrain the proposal keeps the prediction, along the rest it follows the match.
        Returns (mean, covariance, log of the integral of likelihood x motion density), the last
        the particle's weight factor."""
        information = self.information(field, matched, points)
        motion_info = inverse3(motion_cov)
        offset = np.asarray(predicted, dtype=float) - matched
        offset[2] = wrap(offset[2])
        info = information / self.p.ogain + motion_info
        weight_cov = inverse3(info)
        proposal_gain = self.p.proposalGain if self.p.proposalGain > 0 else self.p.ogain
        if proposal_gain == self.p.ogain:
            cov = weight_cov
        else:
            cov = inverse3(information / proposal_gain + motion_info)
        cov = 0.5 * (cov + cov.T)
        mean = matched + cov @ (motion_info @ offset)
        mean[2] = wrap(mean[2])
        loglik = self.loglik(field, matched[None], points)[0] / self.p.ogain
        # integral of exp(-q/2 (x-m)' I (x-m)) N(x; p, S) dx with (S + I^-1)^-1 = P - P cov P
        mahalanobis = offset @ (motion_info - motion_info @ weight_cov @ motion_info) @ offset
        logdet = np.log(determinant3(motion_cov)) + np.log(determinant3(info))
        return mean, cov, loglik - 0.5 * mahalanobis - 0.5 * logdet


class MotionModel:
    """Odometry motion model with gmapping's four error parameters (wiki meaning): translation
    noise srr per metre + srt per radian, rotation noise str per metre + stt per radian."""

    MIN_SIGMA_XY = 0.002  # m, so a stationary update still has a proper density
    MIN_SIGMA_YAW = 0.002  # rad

    def __init__(self, params):
        self.p = params

    def sigmas(self, odometry):
        rho, theta = float(np.hypot(odometry[0], odometry[1])), abs(float(odometry[2]))
        s_xy = self.p.srr * rho + self.p.srt * theta + self.MIN_SIGMA_XY
        s_yaw = self.p.str * rho + self.p.stt * theta + self.MIN_SIGMA_YAW
        return np.array([s_xy, s_xy, s_yaw])

    def sample(self, previous, odometry, rng):
        """A pose drawn from p(x_t | x_{t-1} = previous, u = odometry), odometry the relative
        motion (x, y, yaw) in the previous pose's frame."""
        noisy = np.asarray(odometry, dtype=float) + rng.normal(0.0, self.sigmas(odometry))
        return compose(previous, noisy)

    def covariance(self, previous, odometry):
        """Covariance (3x3, map frame) of the predicted pose compose(previous, odometry); the
        translational noise is isotropic, so it needs no rotation into the map frame."""
        return np.diag(self.sigmas(odometry) ** 2)
