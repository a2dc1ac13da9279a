"""ROS message conversions for the simulator node (the only module of the core that imports
message types)."""
import math

from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
import rospy


def stamp(sim_time: float) -> rospy.Time:
    return rospy.Time.from_sec(sim_time)


def clock_message(sim_time: float) -> Clock:
    msg = Clock()
    msg.clock = stamp(sim_time)
    return msg


def ground_truth_odometry(sim_time: float, pose, v: float, omega: float, frame_id="map",
                          child_frame_id="base_link") -> Odometry:
    """nav_msgs/Odometry of the true pose in ``frame_id``, twist in the child frame (REP 105)."""
    msg = Odometry()
    msg.header.stamp = stamp(sim_time)
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    msg.pose.pose.position.x = pose.x
    msg.pose.pose.position.y = pose.y
    msg.pose.pose.orientation.z = math.sin(pose.yaw / 2.0)
    msg.pose.pose.orientation.w = math.cos(pose.yaw / 2.0)
    msg.twist.twist.linear.x = v
    msg.twist.twist.angular.z = omega
    return msg
