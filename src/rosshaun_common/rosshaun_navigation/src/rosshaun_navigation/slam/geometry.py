"""Planar pose arithmetic on numpy arrays: poses are (..., 3) arrays of x, y, yaw."""
import numpy as np


def wrap(angle):
    """Angle(s) into [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def compose(a, b):
    """a (+) b: pose b given in frame a, expressed in a's parent frame."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = a[..., 0] + c * b[..., 0] - s * b[..., 1]
    y = a[..., 1] + s * b[..., 0] + c * b[..., 1]
    return np.stack([x, y, wrap(a[..., 2] + b[..., 2])], axis=-1)


def inverse(a):
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = -c * a[..., 0] - s * a[..., 1]
    y = s * a[..., 0] - c * a[..., 1]
    return np.stack([x, y, wrap(-a[..., 2])], axis=-1)


def relative(a, b):
    """Pose b expressed in frame a: inverse(a) (+) b."""
    return compose(inverse(a), b)


def transform_points(pose, points):
    """Points (M, 2) in frame ``pose`` (3,) into the parent frame: (M, 2); for poses (K, 3): (K, M, 2)."""
    pose = np.asarray(pose, dtype=float)
    c, s = np.cos(pose[..., 2])[..., None], np.sin(pose[..., 2])[..., None]
    x = pose[..., 0][..., None] + c * points[:, 0] - s * points[:, 1]
    y = pose[..., 1][..., None] + s * points[:, 0] + c * points[:, 1]
    return np.stack([x, y], axis=-1)
