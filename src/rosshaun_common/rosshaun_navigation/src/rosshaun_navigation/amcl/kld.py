"""KLD-sampling (Fox 2003) and the histogram bins it counts, shared with the cluster estimate.

The number of particles needed so that, with probability 1 - delta, the KL divergence between
the particle approximation and the true posterior stays below ``kld_err``, when the particles
occupy ``k`` histogram bins, is bounded by the Wilson-Hilferty approximation of the chi-square
quantile::

    n = (k - 1) / (2 err) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) * z)^3

``z`` is the upper (1 - delta) quantile of the standard normal (amcl's ``kld_z``). Bins are
amcl's: 0.5 m x 0.5 m x 10 deg.
"""
import math

import numpy as np

BIN_SIZE = (0.5, 0.5, math.radians(10.0))
THETA_BINS = int(round(2.0 * math.pi / BIN_SIZE[2]))
_OFFSET = 1 << 20
_BITS = 21


def kld_limit(k, err, z, min_particles, max_particles):
    """Particles needed for ``k`` occupied bins (scalar or array), clamped to [min, max]. A single
    bin needs no more than the minimum (the chi-square bound is 0 for k = 1)."""
    k = np.asarray(k, dtype=float)
    km1 = np.maximum(k - 1.0, 1.0)
    b = 2.0 / (9.0 * km1)
    n = np.ceil(km1 / (2.0 * err) * (1.0 - b + np.sqrt(b) * z) ** 3)
    n = np.where(k <= 1.0, min_particles, n)
    n = np.clip(n, min_particles, max_particles).astype(np.int64)
    return int(n) if n.ndim == 0 else n


def bin_indices(poses):
    """Integer bin (ix, iy, itheta) of each pose; itheta in [0, THETA_BINS)."""
    ix = np.floor(poses[:, 0] / BIN_SIZE[0]).astype(np.int64)
    iy = np.floor(poses[:, 1] / BIN_SIZE[1]).astype(np.int64)
    ith = np.floor((poses[:, 2] + math.pi) / BIN_SIZE[2]).astype(np.int64) % THETA_BINS
    return ix, iy, ith


def bin_keys(ix, iy, ith):
    """One int64 per bin (positions within +-500 km at 0.5 m bins)."""
    return ((ix + _OFFSET) << (2 * _BITS)) | ((iy + _OFFSET) << _BITS) | ith


def kld_sample_count(poses, err, z, min_particles, max_particles):
    """How many of ``poses`` (drawn one by one, in order) KLD-sampling keeps: amcl's loop adds
    samples until their count exceeds the bound for the bins occupied so far. Vectorised: the
    number of occupied bins after each sample is the running count of first occurrences."""
    n = len(poses)
    keys = bin_keys(*bin_indices(poses))
    _, first = np.unique(keys, return_index=True)
    new_bin = np.zeros(n, dtype=np.int64)
    new_bin[first] = 1
    occupied = np.cumsum(new_bin)
    limits = kld_limit(occupied, err, z, min_particles, max_particles)
    counts = np.arange(1, n + 1)
    done = np.flatnonzero(counts > limits)
    return int(done[0] + 1) if done.size else n
