"""Pose estimate: particles grouped into clusters of adjacent histogram bins (amcl's kd-tree
clustering, with heading bins wrapping around at +-pi), each with its weight, mean and
covariance. The estimate is the heaviest cluster."""
import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .kld import THETA_BINS, bin_indices, bin_keys

_NEIGHBOURS = np.array([o for o in itertools.product((-1, 0, 1), repeat=3) if o != (0, 0, 0)], dtype=np.int64)


@dataclass(frozen=True)
class Cluster:
    weight: float           # sum of the normalised particle weights in the cluster
    mean: np.ndarray        # (x, y, yaw)
    covariance: np.ndarray  # 3 x 3; yaw variance from the circular spread, no x/y-yaw terms (as amcl)
    count: int


def cluster_labels(poses):
    """Cluster index of each particle: connected components of occupied bins (26-neighbourhood)."""
    ix, iy, ith = bin_indices(poses)
    keys = bin_keys(ix, iy, ith)
    unique, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    bx, by, bth = ix[first], iy[first], ith[first]
    rows, cols = [], []
    for dx, dy, dth in _NEIGHBOURS:
        nk = bin_keys(bx + dx, by + dy, (bth + dth) % THETA_BINS)
        pos = np.searchsorted(unique, nk)
        pos = np.minimum(pos, len(unique) - 1)
        hit = unique[pos] == nk
        rows.append(np.flatnonzero(hit))
        cols.append(pos[hit])
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(unique), len(unique)))
    _, bin_label = connected_components(graph, directed=False)
    return bin_label[inverse]


def weighted_stats(poses, weights):
    """Weighted mean and covariance of poses (weights need not sum to 1)."""
    total = weights.sum()
    w = weights / total
    mx, my = w @ poses[:, 0], w @ poses[:, 1]
    c, s = w @ np.cos(poses[:, 2]), w @ np.sin(poses[:, 2])
    cov = np.zeros((3, 3))
    dx, dy = poses[:, 0] - mx, poses[:, 1] - my
    cov[0, 0], cov[1, 1] = w @ (dx * dx), w @ (dy * dy)
    cov[0, 1] = cov[1, 0] = w @ (dx * dy)
    resultant = min(math.hypot(c, s), 1.0)
    cov[2, 2] = -2.0 * math.log(resultant) if resultant > 0.0 else (math.pi ** 2) / 3.0
    return np.array([mx, my, math.atan2(s, c)]), cov


def clusters(poses, weights):
    """All clusters, heaviest first; the statistics of all clusters in one pass (bincount)."""
    labels = cluster_labels(poses)
    n = labels.max() + 1
    w = weights / weights.sum()
    x, y, yaw = poses[:, 0], poses[:, 1], poses[:, 2]

    def total(values):
        return np.bincount(labels, weights=w * values, minlength=n)

    wsum = np.bincount(labels, weights=w, minlength=n)
    keep = np.flatnonzero(wsum > 0.0)
    safe = np.where(wsum > 0.0, wsum, 1.0)
    mx, my = total(x) / safe, total(y) / safe
    mc, ms = total(np.cos(yaw)) / safe, total(np.sin(yaw)) / safe
    vxx = np.maximum(total(x * x) / safe - mx * mx, 0.0)
    vyy = np.maximum(total(y * y) / safe - my * my, 0.0)
    vxy = total(x * y) / safe - mx * my
    resultant = np.minimum(np.hypot(mc, ms), 1.0)
    with np.errstate(divide="ignore"):
        vaa = np.where(resultant > 0.0, -2.0 * np.log(resultant), (math.pi ** 2) / 3.0)
    counts = np.bincount(labels, minlength=n)
    result = []
    for k in keep[np.argsort(-wsum[keep], kind="stable")]:
        cov = np.array([[vxx[k], vxy[k], 0.0], [vxy[k], vyy[k], 0.0], [0.0, 0.0, vaa[k]]])
        result.append(Cluster(float(wsum[k]), np.array([mx[k], my[k], math.atan2(ms[k], mc[k])]), cov, int(counts[k])))
    return result
