"""Conversions between rosshaun_navigation's value types and ROS messages (message classes only;
no node or roscore needed)."""
import math

import numpy as np
from geometry_msgs.msg import Pose, Quaternion
from nav_msgs.msg import MapMetaData, OccupancyGrid

from .occupancy import OccupancyMap


def yaw_to_quaternion(yaw: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def quaternion_to_yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def map_metadata(grid: OccupancyMap, stamp=None) -> MapMetaData:
    info = MapMetaData()
    if stamp is not None:
        info.map_load_time = stamp
    info.resolution = grid.resolution
    info.width, info.height = grid.width, grid.height
    ox, oy, yaw = grid.origin
    info.origin = Pose()
    info.origin.position.x, info.origin.position.y = ox, oy
    info.origin.orientation = yaw_to_quaternion(yaw)
    return info


def to_occupancy_grid(grid: OccupancyMap, stamp=None) -> OccupancyGrid:
    msg = OccupancyGrid()
    msg.header.frame_id = grid.frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.info = map_metadata(grid, stamp)
    msg.data = grid.data.ravel().tolist()
    return msg


def from_occupancy_grid(msg: OccupancyGrid) -> OccupancyMap:
    info = msg.info
    data = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    origin = (info.origin.position.x, info.origin.position.y, quaternion_to_yaw(info.origin.orientation))
    return OccupancyMap(data, info.resolution, origin, msg.header.frame_id or "map")
