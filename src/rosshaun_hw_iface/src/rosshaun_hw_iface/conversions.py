"""Conversions between the cores' values and ROS messages (message classes only, no rospy)."""
import math

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Quaternion, TransformStamped
from nav_msgs.msg import Odometry
from rosshaun_msgs.srv import MowerStateRequest
from sensor_msgs.msg import Imu, JointState, Range

from .base_controller import covariance_matrix

SRF_NAMES = ("left_front", "left_middle_front", "right_middle_front", "right_front")  # SrfRaw index order


def yaw_quaternion(yaw: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def odometry_msg(state, stamp, params) -> Odometry:
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = params.odom_frame_id
    msg.child_frame_id = params.base_frame_id
    msg.pose.pose.position.x = state.x
    msg.pose.pose.position.y = state.y
    msg.pose.pose.orientation = yaw_quaternion(state.yaw)
    msg.pose.covariance = covariance_matrix(params.pose_covariance_diagonal)
    msg.twist.twist.linear.x = state.linear
    msg.twist.twist.angular.z = state.angular
    msg.twist.covariance = covariance_matrix(params.twist_covariance_diagonal)
    return msg


def transform_msg(x, y, yaw, stamp, parent, child) -> TransformStamped:
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.translation.y = y
    t.transform.rotation = yaw_quaternion(yaw)
    return t


def srf_ranges(msg, dims, stamp, max_age_ms):
    """(name, Range) for each SRF02 entry of a SrfRaw whose reading is fresh. REP 117: no echo is
    +inf (nothing within max_range)."""
    srf = dims.srf02
    out = []
    for i, name in enumerate(SRF_NAMES):
        if msg.age_ms[i] > max_age_ms:
            continue
        r = Range()
        r.header.stamp = stamp
        r.header.frame_id = f"srf02_{name}"
        r.radiation_type = Range.ULTRASOUND
        r.field_of_view = srf.field_of_view
        r.min_range = srf.min_range
        r.max_range = srf.max_range
        cm = msg.range_cm[i]
        r.range = math.inf if cm == 0 else cm / 100.0
        out.append((name, r))
    return out


def bumper_range(closed: bool, stamp) -> Range:
    """The bumper as a fixed-distance ranger (min_range == max_range, REP 117): -inf = contact."""
    r = Range()
    r.header.stamp = stamp
    r.header.frame_id = "bumper_link"
    r.radiation_type = Range.INFRARED
    r.field_of_view = 0.0
    r.min_range = r.max_range = 0.0
    r.range = -math.inf if closed else math.inf
    return r


def mower_state_request(change) -> MowerStateRequest:
    return MowerStateRequest(mask=change.mask, reset=change.reset, start=change.start, mow=change.mow,
                             estop=change.estop)


def diagnostic_status(name, hardware_id, level, message, values) -> DiagnosticStatus:
    return DiagnosticStatus(level=level, name=name, message=message, hardware_id=hardware_id,
                            values=[KeyValue(k, v) for k, v in values])


def imu_msg(sample, stamp, params) -> Imu:
    msg = Imu()
    msg.header.stamp = stamp
    msg.header.frame_id = params.frame_id
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = sample.orientation
    msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = sample.angular_velocity
    msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = sample.linear_acceleration
    for field, diagonal in (("orientation_covariance", params.orientation_covariance),
                            ("angular_velocity_covariance", params.angular_velocity_covariance),
                            ("linear_acceleration_covariance", params.linear_acceleration_covariance)):
        cov = [0.0] * 9
        cov[0], cov[4], cov[8] = diagonal
        setattr(msg, field, cov)
    return msg


def joint_state_msg(state, names, stamp) -> JointState:
    """WheelJointState -> sensor_msgs/JointState for robot_state_publisher (no efforts: none measured)."""
    msg = JointState(name=list(names), position=list(state.position), velocity=list(state.velocity))
    msg.header.stamp = stamp
    return msg
