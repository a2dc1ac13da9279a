"""Every rosshaun_msgs message and service generates and survives a serialise/deserialise round
trip with non-default values in every field."""
import io
import inspect

import genpy
import pytest
import rospy

import rosshaun_msgs.msg
import rosshaun_msgs.srv

MESSAGES = sorted(
    (cls for _, cls in inspect.getmembers(rosshaun_msgs.msg, inspect.isclass) if issubclass(cls, genpy.Message)),
    key=lambda c: c._type)
SERVICES = sorted((cls for _, cls in inspect.getmembers(rosshaun_msgs.srv, inspect.isclass)
                   if hasattr(cls, "_request_class")), key=lambda c: c._type)

EXPECTED_MESSAGES = {"ChangeState", "ControllerState", "Launch", "SrfRaw", "Status", "StepperFeedback",
                     "StepperSetpoint"}


def _value(slot_type, seed):
    """A value for a field of ``slot_type`` that differs from the type's default."""
    if slot_type.endswith("]"):
        base, size = slot_type[:-1].split("[")
        count = int(size) if size else 3
        return [_value(base, seed + i) for i in range(count)]
    if slot_type == "bool":
        return True
    if slot_type in ("float32", "float64"):
        return 0.5 + seed  # exactly representable in float32
    if slot_type.startswith("uint") or slot_type in ("byte", "char"):
        return 1 + seed % 100
    if slot_type.startswith("int"):
        return -1 - seed % 100
    if slot_type == "string":
        return f"value-{seed}"
    if slot_type == "time":
        return rospy.Time(1 + seed, 500)
    if slot_type == "duration":
        return rospy.Duration(-1 - seed, 500)
    msg_class = genpy.message.get_message_class(slot_type if "/" in slot_type else "std_msgs/" + slot_type)
    return _filled(msg_class, seed)


def _filled(msg_class, seed=1):
    msg = msg_class()
    for i, (name, slot_type) in enumerate(zip(msg.__slots__, msg._slot_types)):
        setattr(msg, name, _value(slot_type, seed + i))
    return msg


def _roundtrip(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    copy = type(msg)()
    copy.deserialize(buf.getvalue())
    return copy


def test_every_thesis_message_exists():
    assert EXPECTED_MESSAGES <= {c.__name__ for c in MESSAGES}
    assert "rosshaun_msgs/MowerState" in {s._type for s in SERVICES}


@pytest.mark.parametrize("msg_class", MESSAGES, ids=lambda c: c._type)
def test_message_roundtrip(msg_class):
    msg = _filled(msg_class)
    copy = _roundtrip(msg)
    assert copy == msg
    if msg.__slots__:
        assert msg != msg_class(), "filled message should differ from the default"


@pytest.mark.parametrize("srv_class", SERVICES, ids=lambda c: c._type)
@pytest.mark.parametrize("part", ["_request_class", "_response_class"])
def test_service_roundtrip(srv_class, part):
    msg = _filled(getattr(srv_class, part))
    assert _roundtrip(msg) == msg


def test_state_constants_are_distinct_and_dense():
    from rosshaun_msgs.msg import ControllerState

    names = ["INIT", "IDLE", "RUN", "MOW", "BLOCKED", "ERROR", "SLEEP"]
    values = [getattr(ControllerState, n) for n in names]
    assert values == list(range(ControllerState.NUM_STATES))


def test_change_state_mask_bits_match_service():
    from rosshaun_msgs.msg import ChangeState
    from rosshaun_msgs.srv import MowerStateRequest

    for bit in ("RESET", "START", "MOW", "ESTOP"):
        assert getattr(ChangeState, bit) == getattr(MowerStateRequest, bit)
    bits = [ChangeState.RESET, ChangeState.START, ChangeState.MOW, ChangeState.ESTOP]
    assert sum(bits) == 15 and all(b & (b - 1) == 0 for b in bits)


def test_srf_raw_is_fixed_size():
    from rosshaun_msgs.msg import SrfRaw

    msg = _filled(SrfRaw)
    msg.range_cm = [1, 2, 3]  # wrong length must not serialise silently
    with pytest.raises((genpy.SerializationError, ValueError, Exception)):
        msg.serialize(io.BytesIO())
