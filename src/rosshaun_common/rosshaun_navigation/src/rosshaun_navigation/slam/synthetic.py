"""A small synthetic world for tests and the rostest, with no simulator needed: walls as line
segments, exact ray casting, a drive with drifting odometry, and the true raster of the walls."""
import numpy as np

from ..occupancy import FREE, OCCUPIED, OccupancyMap
from .geometry import compose, relative, wrap


def box(x0, y0, x1, y1):
    return [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]


def room_world():
    """An 8 m x 6 m room with a partition wall and two boxes: enough structure to match."""
    walls = box(0.0, 0.0, 8.0, 6.0)
    walls += [(4.0, 0.0, 4.0, 3.5)]
    walls += box(1.5, 4.0, 2.3, 4.6) + box(6.0, 1.0, 6.5, 2.2)
    return np.array(walls, dtype=float)


def cast(segments, pose, angles, max_range):
    """Ranges from ``pose`` (x, y, yaw) along ``angles`` (laser frame): inf where nothing is hit
    within max_range."""
    x, y, yaw = pose
    if len(segments) == 0:
        return np.full(np.shape(angles), np.inf)
    d = np.stack([np.cos(yaw + angles), np.sin(yaw + angles)], axis=-1)  # (R, 2)
    p = segments[:, :2]
    e = segments[:, 2:] - p  # (S, 2)
    q = p - np.array([x, y])  # (S, 2)
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (q[None, :, 0] * e[None, :, 1] - q[None, :, 1] * e[None, :, 0]) / denom
        u = (q[None, :, 0] * d[:, None, 1] - q[None, :, 1] * d[:, None, 0]) / denom
    valid = (np.abs(denom) > 1e-12) & (t > 1e-9) & (u >= 0) & (u <= 1)
    t = np.where(valid, t, np.inf).min(axis=1)
    return np.where(t <= max_range, t, np.inf)


def loop_path(waypoints, step=0.1, turn_step=0.1):
    """Ground-truth poses driving straight between waypoints, turning on the spot at each."""
    poses = []
    pose = np.array([waypoints[0][0], waypoints[0][1], 0.0])
    first = np.array(waypoints[1]) - np.array(waypoints[0])
    pose[2] = np.arctan2(first[1], first[0])
    poses.append(pose.copy())
    for target in waypoints[1:]:
        heading = np.arctan2(target[1] - pose[1], target[0] - pose[0])
        while abs(wrap(heading - pose[2])) > 1e-9:
            pose[2] = wrap(pose[2] + np.clip(wrap(heading - pose[2]), -turn_step, turn_step))
            poses.append(pose.copy())
        dist = np.hypot(target[0] - pose[0], target[1] - pose[1])
        n = max(int(np.ceil(dist / step)), 1)
        start = pose[:2].copy()
        for k in range(1, n + 1):
            pose[:2] = start + (np.array(target) - start) * k / n
            poses.append(pose.copy())
    return np.array(poses)


def drifting_odometry(truth, rng, trans_noise=0.02, rot_noise=0.02, yaw_bias=0.01):
    """Odometry integrating noisy increments of the true motion, with a yaw bias per radian and
    per metre, as wheel slip in turns gives."""
    odom = [truth[0].copy()]
    for a, b in zip(truth[:-1], truth[1:]):
        inc = relative(a, b)
        dist, turn = np.hypot(inc[0], inc[1]), abs(inc[2])
        noisy = inc + np.array([
            rng.normal(0, trans_noise * dist),
            rng.normal(0, trans_noise * dist * 0.5),
            rng.normal(0, rot_noise * turn + 0.5 * rot_noise * dist) + yaw_bias * (turn + dist),
        ])
        odom.append(compose(odom[-1], noisy))
    return np.array(odom)


def true_raster(segments, resolution, origin, width, height):
    """Occupied cells along the walls, everything else free."""
    grid = OccupancyMap.empty(width, height, resolution, origin, value=FREE)
    for x0, y0, x1, y1 in segments:
        n = int(np.ceil(np.hypot(x1 - x0, y1 - y0) / (0.25 * resolution))) + 1
        xs, ys = np.linspace(x0, x1, n), np.linspace(y0, y1, n)
        c, r = grid.world_to_cell(xs, ys)
        ok = grid.in_bounds(c, r)
        grid.data[r[ok], c[ok]] = OCCUPIED
    return grid
