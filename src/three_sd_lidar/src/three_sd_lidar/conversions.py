"""Conversions between the core's value types and ROS messages (no rospy import here)."""
import math

import numpy as np
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import LaserScan, Range

from three_sd_lidar.driver import Scan


def to_laser_scan(scan: Scan, frame_id: str, range_min: float, range_max: float, stamp) -> LaserScan:
    """A LaserScan; rays without a value (0) become +inf, "no return" in REP 117.

    ``stamp`` is the rospy.Time of ``scan.stamp`` (passed in so this stays free of rospy).
    """
    msg = LaserScan()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.angle_min = float(scan.angle_min)
    msg.angle_max = float(scan.angle_max)
    msg.angle_increment = float(scan.angle_increment)
    msg.time_increment = float(scan.time_increment)
    msg.scan_time = float(scan.scan_time)
    msg.range_min = float(range_min)
    msg.range_max = float(range_max)
    ranges = np.where(scan.ranges > 0, scan.ranges, np.inf)
    msg.ranges = ranges.astype(float).tolist()
    return msg


def to_range(distance: float, frame_id: str, field_of_view: float, min_range: float,
             max_range: float, stamp) -> Range:
    """An ultrasonic reading; no echo (0) becomes +inf (REP 117, as sensor_msgs/Range says)."""
    msg = Range()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.radiation_type = Range.ULTRASOUND
    msg.field_of_view = float(field_of_view)
    msg.min_range = float(min_range)
    msg.max_range = float(max_range)
    msg.range = float(distance) if distance > 0 else math.inf
    return msg


def turret_transform(parent: str, child: str, yaw: float, stamp) -> TransformStamped:
    """The rotating ultrasonic sensor's frame in laser_link: a pure yaw."""
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.rotation.z = math.sin(yaw / 2.0)
    t.transform.rotation.w = math.cos(yaw / 2.0)
    return t


def yaw_of(quaternion) -> float:
    q = quaternion
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
