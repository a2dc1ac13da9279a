"""Step counts -> wheel joint angles for joint_states, and the joint names against the URDF."""
import math
import os
import xml.etree.ElementTree as ET

import genpy
import numpy as np
import pytest

from rosshaun_description.dimensions import load_dimensions
from rosshaun_description.urdf import build_urdf
from rosshaun_hw_iface import conversions
from rosshaun_hw_iface.base_controller import ParameterError
from rosshaun_hw_iface.wheel_joints import PARAMETERS, WheelJointParams, WheelJoints

DIMS = load_dimensions()
INT32_MAX = (1 << 31) - 1


def params(**overrides):
    return WheelJointParams.from_params(lambda name, default: overrides.get(name, default), DIMS)


def test_default_joint_names_are_the_urdfs_continuous_wheel_joints():
    robot = ET.fromstring(build_urdf(DIMS))
    continuous = {j.get("name"): j for j in robot.findall("joint") if j.get("type") == "continuous"}
    p = params()
    assert set(p.names) == set(continuous)
    for name, side in zip(p.names, ("left", "right")):
        joint = continuous[name]
        assert joint.find("child").get("link") == f"{side}_wheel_link"
        # about +y: a positive angle rolls the robot forward, as the counters count forward positive
        assert [float(v) for v in joint.find("axis").get("xyz").split()] == [0.0, 1.0, 0.0]


def test_one_revolution_of_steps_is_one_turn():
    joints = WheelJoints(params())
    u = DIMS.drive.steps_per_wheel_rev
    joints.update(0, 0, 0.0)
    state = joints.update(int(u // 4), -int(u // 4), 0.5)
    assert state.position == pytest.approx((math.pi / 2, -math.pi / 2))
    assert state.velocity == pytest.approx((math.pi, -math.pi))
    state = joints.update(int(u), -int(u), 1.0)   # a full turn: back at zero
    assert state.position == pytest.approx((0.0, 0.0), abs=1e-12)


def test_angles_stay_in_minus_pi_to_pi_and_follow_a_random_walk_exactly():
    rng = np.random.default_rng(7)
    u = DIMS.drive.steps_per_wheel_rev
    joints = WheelJoints(params())
    counts = np.cumsum(rng.integers(-400, 401, size=(2000, 2)), axis=0)
    for k, (left, right) in enumerate(counts):
        state = joints.update(int(left), int(right), 0.05 * k)
        for angle, steps in zip(state.position, (left, right)):
            assert -math.pi <= angle < math.pi
            expected = 2.0 * math.pi * (steps % u) / u
            assert math.isclose(math.remainder(angle - expected, 2.0 * math.pi), 0.0, abs_tol=1e-9)


def test_counter_wrap_is_a_small_step_not_a_jump():
    u = DIMS.drive.steps_per_wheel_rev
    joints = WheelJoints(params())
    before = joints.update(INT32_MAX - 99, 0, 0.0)
    after = joints.update(-(1 << 31) + 100, 0, 0.1)   # 200 steps forward across the wrap
    turned = math.remainder(after.position[0] - before.position[0], 2.0 * math.pi)
    assert turned == pytest.approx(2.0 * math.pi * 200 / u)
    assert after.velocity[0] == pytest.approx(2.0 * math.pi * 200 / u / 0.1)


def test_velocity_is_kept_when_two_counts_share_a_stamp():
    joints = WheelJoints(params())
    joints.update(0, 0, 0.0)
    first = joints.update(100, 100, 0.1)
    again = joints.update(100, 100, 0.1)
    assert again.velocity == first.velocity
    assert again.position == first.position


@pytest.mark.parametrize("name, value, message", [
    ("steps_per_wheel_rev", 0, "~steps_per_wheel_rev: must be a number > 0"),
    ("steps_per_wheel_rev", True, "~steps_per_wheel_rev"),
    ("left_wheel_joint", "", "~left_wheel_joint: must be a joint name"),
    ("right_wheel_joint", "left_wheel_joint", "must differ"),
    ("publish_rate", -1.0, "~publish_rate: must be a number >= 0"),
])
def test_bad_parameters_are_named(name, value, message):
    with pytest.raises(ParameterError, match=message):
        params(**{name: value})


def test_publish_rate_thins_the_20_hz_feedback_and_zero_keeps_every_message():
    stamps = [100.0 + 0.05 * i for i in range(40)]            # 2 s of stepper_feedback
    capped, every = WheelJoints(params(publish_rate=10.0)), WheelJoints(params(publish_rate=0.0))
    assert sum(capped.due(t) for t in stamps) == 20
    assert sum(every.due(t) for t in stamps) == 40
    assert capped.due(5.0)                                    # a clock that went back: due at once


def test_joint_state_message_names_and_values():
    joints = WheelJoints(params())
    joints.update(0, 0, 0.0)
    state = joints.update(100, 200, 1.0)
    msg = conversions.joint_state_msg(state, params().names, genpy.Time(12, 5))
    assert msg.name == ["left_wheel_joint", "right_wheel_joint"]
    assert msg.position == list(state.position)
    assert msg.velocity == list(state.velocity)
    assert msg.effort == []
    assert msg.header.stamp == genpy.Time(12, 5)


def test_every_parameter_is_in_the_readme():
    with open(os.path.join(os.path.dirname(__file__), "..", "..", "README.md")) as f:
        text = f.read()
    assert [name for name, _, _ in PARAMETERS if f"`~{name}`" not in text] == []
