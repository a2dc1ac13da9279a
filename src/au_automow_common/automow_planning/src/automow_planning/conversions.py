"""Plan and coverage values <-> ROS messages (message classes only; no node or roscore needed)."""
import math

from geometry_msgs.msg import Pose, PoseArray, PoseStamped, Quaternion
from move_base_msgs.msg import MoveBaseGoal
from nav_msgs.msg import Path


def yaw_quaternion(yaw) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def waypoint_pose(wp) -> Pose:
    pose = Pose()
    pose.position.x, pose.position.y = wp.x, wp.y
    pose.orientation = yaw_quaternion(wp.yaw)
    return pose


def waypoint_goal(wp, frame_id, stamp=None) -> MoveBaseGoal:
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = frame_id
    if stamp is not None:
        goal.target_pose.header.stamp = stamp
    goal.target_pose.pose = waypoint_pose(wp)
    return goal


def plan_path(waypoints, frame_id, stamp=None) -> Path:
    path = Path()
    path.header.frame_id = frame_id
    if stamp is not None:
        path.header.stamp = stamp
    for wp in waypoints:
        ps = PoseStamped()
        ps.header = path.header
        ps.pose = waypoint_pose(wp)
        path.poses.append(ps)
    return path


def pose_array(waypoints, frame_id, stamp=None) -> PoseArray:
    msg = PoseArray()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.poses = [waypoint_pose(wp) for wp in waypoints]
    return msg
