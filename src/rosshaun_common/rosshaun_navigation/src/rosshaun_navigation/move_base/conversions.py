"""Conversions between the move_base core's arrays and ROS messages (message classes only)."""
import math

import numpy as np
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path

from ..conversions import quaternion_to_yaw, yaw_to_quaternion


def poses_to_path(poses, frame_id, stamp=None) -> Path:
    """N x 3 (x, y, yaw) poses as a nav_msgs/Path."""
    path = Path()
    path.header.frame_id = frame_id
    if stamp is not None:
        path.header.stamp = stamp
    for x, y, yaw in np.asarray(poses, float).reshape(-1, 3):
        ps = PoseStamped()
        ps.header = path.header
        ps.pose.position.x, ps.pose.position.y = float(x), float(y)
        ps.pose.orientation = yaw_to_quaternion(float(yaw))
        path.poses.append(ps)
    return path


def pose_to_xyyaw(pose):
    """geometry_msgs/Pose -> (x, y, yaw)."""
    return pose.position.x, pose.position.y, quaternion_to_yaw(pose.orientation)


def transform_to_xyyaw(transform):
    """geometry_msgs/Transform -> (x, y, yaw)."""
    return transform.translation.x, transform.translation.y, quaternion_to_yaw(transform.rotation)


def compose(a, b):
    """Pose ``b`` given in frame ``a`` (both (x, y, yaw)), expressed in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]


def range_contact(msg) -> bool:
    """A bumper published as sensor_msgs/Range: closed when it reports a finite range below
    max_range, or -inf (REP 117: a detection closer than min_range)."""
    r = msg.range
    return r == -math.inf or (math.isfinite(r) and r < msg.max_range)
