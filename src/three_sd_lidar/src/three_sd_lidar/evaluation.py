"""Scoring scans against known geometry (tests, benchmarks): where do the rays' points land?

Geometry is given as wall segments (``seg_a``, ``seg_b``: (M, 2) end points) and circles
(``circ_center`` (K, 2), ``circ_radius`` (K,)) in a fixed frame, e.g. a simulated world.
"""
import math

import numpy as np

from three_sd_lidar.driver import Scan


def scan_points(scan: Scan, laser_pose) -> np.ndarray:
    """(N, 2) points of the scan's valid rays placed with ``laser_pose`` = (x, y, yaw)."""
    x, y, yaw = laser_pose
    ok = scan.ranges > 0
    heading = yaw + scan.angles[ok]
    r = scan.ranges[ok]
    return np.column_stack([x + r * np.cos(heading), y + r * np.sin(heading)])


def distance_to_geometry(points, seg_a, seg_b, circ_center=None, circ_radius=None) -> np.ndarray:
    """Distance of each point to the nearest segment or circle outline [m]."""
    p = np.asarray(points, dtype=float)[:, None, :]
    best = np.full(len(points), np.inf)
    if len(seg_a):
        a = np.asarray(seg_a, dtype=float)[None]
        d = np.asarray(seg_b, dtype=float)[None] - a
        length2 = np.maximum(np.sum(d * d, axis=2), 1e-18)
        t = np.clip(np.sum((p - a) * d, axis=2) / length2, 0.0, 1.0)
        nearest = a + t[..., None] * d
        best = np.minimum(best, np.min(np.linalg.norm(p - nearest, axis=2), axis=1))
    if circ_center is not None and len(circ_center):
        centre = np.asarray(circ_center, dtype=float)[None]
        ring = np.abs(np.linalg.norm(p - centre, axis=2) - np.asarray(circ_radius, dtype=float)[None])
        best = np.minimum(best, np.min(ring, axis=1))
    return best


def laser_pose_in(base_pose, turret_x: float, turret_y: float):
    """laser_link (x, y, yaw) for a base_link pose (x, y, yaw) and the turret's mount."""
    x, y, yaw = base_pose
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * turret_x - s * turret_y, y + s * turret_x + c * turret_y, yaw
