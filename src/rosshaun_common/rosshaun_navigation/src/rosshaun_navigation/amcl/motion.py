"""Odometry motion models of a differential drive, sampled for all particles at once.

Both are amcl's ``diff`` models (Thrun et al., Probabilistic Robotics, table 5.6): the odometry
change between two poses is split into rotation ``rot1``, translation ``trans`` and rotation
``rot2``; each is perturbed by zero-mean Gaussian noise whose spread grows with the motion.

* ``diff`` reproduces amcl's original model, which passes the *variance* expression
  ``alpha1 * rot^2 + alpha2 * trans^2`` as the standard deviation (kept so amcl's tuned alphas
  behave the same).
* ``diff-corrected`` uses its square root as the standard deviation, as the book does.

Rotations count as their smallest difference to driving forwards or backwards, so reversing
does not look like a half turn (amcl does the same).
"""
import math

import numpy as np


def angle_diff(a, b):
    """a - b wrapped to [-pi, pi)."""
    return (np.asarray(a) - np.asarray(b) + math.pi) % (2.0 * math.pi) - math.pi


def odometry_delta(old_pose, new_pose):
    """(rot1, trans, rot2) between two odometry poses (x, y, yaw)."""
    dx, dy = new_pose[0] - old_pose[0], new_pose[1] - old_pose[1]
    trans = math.hypot(dx, dy)
    rot1 = 0.0 if trans < 0.01 else float(angle_diff(math.atan2(dy, dx), old_pose[2]))
    rot2 = float(angle_diff(angle_diff(new_pose[2], old_pose[2]), rot1))
    return rot1, trans, rot2


def noise_std(model, alphas, rot1, trans, rot2):
    """Standard deviations (sd_rot1, sd_trans, sd_rot2) of the three motion components."""
    a1, a2, a3, a4 = alphas
    rot1_n = min(abs(float(angle_diff(rot1, 0.0))), abs(float(angle_diff(rot1, math.pi))))
    rot2_n = min(abs(float(angle_diff(rot2, 0.0))), abs(float(angle_diff(rot2, math.pi))))
    v_rot1 = a1 * rot1_n ** 2 + a2 * trans ** 2
    v_trans = a3 * trans ** 2 + a4 * rot1_n ** 2 + a4 * rot2_n ** 2
    v_rot2 = a1 * rot2_n ** 2 + a2 * trans ** 2
    if model == "diff":
        return v_rot1, v_trans, v_rot2
    if model == "diff-corrected":
        return math.sqrt(v_rot1), math.sqrt(v_trans), math.sqrt(v_rot2)
    raise ValueError(f"unknown odom_model_type {model!r}")


def sample_motion(poses, old_odom, new_odom, alphas, rng, model="diff"):
    """Move particle poses (N x 3, in place) by the odometry change old_odom -> new_odom."""
    rot1, trans, rot2 = odometry_delta(old_odom, new_odom)
    sd_rot1, sd_trans, sd_rot2 = noise_std(model, alphas, rot1, trans, rot2)
    n = len(poses)
    rot1_hat = rot1 - rng.normal(0.0, 1.0, n) * sd_rot1
    trans_hat = trans - rng.normal(0.0, 1.0, n) * sd_trans
    rot2_hat = rot2 - rng.normal(0.0, 1.0, n) * sd_rot2
    heading = poses[:, 2] + rot1_hat
    poses[:, 0] += trans_hat * np.cos(heading)
    poses[:, 1] += trans_hat * np.sin(heading)
    poses[:, 2] = angle_diff(poses[:, 2] + rot1_hat + rot2_hat, 0.0)
    return poses
