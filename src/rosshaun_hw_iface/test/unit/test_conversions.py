"""Message conversions: SRF02 ranges (REP 117 no-echo, stale readings), bumper, odometry, Imu."""
import math

from rosshaun_msgs.msg import SrfRaw
from sensor_msgs.msg import Range

from rosshaun_description.dimensions import load_dimensions
from rosshaun_hw_iface import conversions
from rosshaun_hw_iface.base_controller import BaseControllerParams, OdometryState
from rosshaun_hw_iface.razor import RazorParams, RazorParser, format_line

DIMS = load_dimensions()


def test_srf_names_follow_the_message_indices():
    assert [getattr(SrfRaw, n.upper()) for n in conversions.SRF_NAMES] == [0, 1, 2, 3]


def test_srf_ranges():
    msg = SrfRaw(range_cm=[120, 0, 35, 80], age_ms=[0, 100, 600, 20])
    out = dict(conversions.srf_ranges(msg, DIMS, None, max_age_ms=500))
    assert set(out) == {"left_front", "left_middle_front", "right_front"}  # right_middle_front is stale
    assert out["left_front"].range == 1.2 and out["left_middle_front"].range == math.inf
    assert out["right_front"].header.frame_id == "srf02_right_front"
    assert out["left_front"].radiation_type == Range.ULTRASOUND
    assert out["left_front"].field_of_view == DIMS.srf02.field_of_view


def test_bumper_is_a_fixed_distance_ranger():
    closed, opened = conversions.bumper_range(True, None), conversions.bumper_range(False, None)
    assert closed.range == -math.inf and opened.range == math.inf
    assert closed.min_range == closed.max_range and closed.header.frame_id == "bumper_link"


def test_odometry_message():
    params = BaseControllerParams.from_params(lambda n, d: d, DIMS)
    msg = conversions.odometry_msg(OdometryState(1.0, 2.0, math.pi / 2, 0.3, 0.1), None, params)
    assert (msg.header.frame_id, msg.child_frame_id) == ("odom", "base_link")
    q = msg.pose.pose.orientation
    assert math.isclose(2 * math.atan2(q.z, q.w), math.pi / 2)
    assert msg.pose.covariance[35] == params.pose_covariance_diagonal[5]
    assert msg.twist.twist.linear.x == 0.3 and msg.twist.twist.angular.z == 0.1


def test_imu_message():
    params = RazorParams.from_params(lambda n, d: d)
    [sample] = RazorParser(params).feed(format_line(0, 0, 0, (0, 0, -256), (0, 0, -0.2)))
    msg = conversions.imu_msg(sample, None, params)
    assert msg.header.frame_id == "imu_link"
    assert math.isclose(msg.angular_velocity.z, 0.2)
    assert list(msg.orientation_covariance)[::4] == list(params.orientation_covariance)
