"""js_event decoding from recorded bytes, joy's deadzone scaling, and the pad state."""
import pytest

from rosshaun_teleop.joystick import (JS_EVENT_AXIS, JS_EVENT_BUTTON, JS_EVENT_INIT, JoyParams, JoystickState,
                                      decode_events, scale_axis)

# Recorded by hand from linux/joystick.h's layout: u32 time (LE), s16 value (LE), u8 type, u8 number.
BUTTON_3_DOWN = bytes([0x10, 0x27, 0x00, 0x00, 0x01, 0x00, 0x01, 0x03])     # t=10000 ms, value 1, button 3
AXIS_1_UP_FULL = bytes([0x11, 0x27, 0x00, 0x00, 0x01, 0x80, 0x02, 0x01])    # value -32767, axis 1
INIT_BUTTON_0 = bytes([0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x81, 0x00])     # initial state of button 0


def test_decode_recorded_bytes():
    events, rest = decode_events(BUTTON_3_DOWN + AXIS_1_UP_FULL + INIT_BUTTON_0)
    assert rest == b""
    assert [(e.time_ms, e.value, e.type, e.number) for e in events] == [
        (10000, 1, JS_EVENT_BUTTON, 3), (10001, -32767, JS_EVENT_AXIS, 1), (0, 0, JS_EVENT_BUTTON | JS_EVENT_INIT, 0)]
    assert events[0].is_button and not events[0].is_axis
    assert events[2].is_init and events[2].is_button


def test_partial_event_is_kept_for_the_next_read():
    data = BUTTON_3_DOWN + AXIS_1_UP_FULL[:5]
    events, rest = decode_events(data)
    assert len(events) == 1 and rest == AXIS_1_UP_FULL[:5]
    events, rest = decode_events(rest + AXIS_1_UP_FULL[5:])
    assert events[0].value == -32767 and rest == b""


def test_encode_is_the_inverse_of_decode():
    events, _ = decode_events(BUTTON_3_DOWN + AXIS_1_UP_FULL)
    assert b"".join(e.encode() for e in events) == BUTTON_3_DOWN + AXIS_1_UP_FULL


@pytest.mark.parametrize("raw, deadzone, expected", [
    (0, 0.05, 0.0),
    (1000, 0.05, 0.0),              # inside the deadzone (1638)
    (-32767, 0.05, 1.0),            # full up -> +1 (joy inverts the sign)
    (32767, 0.05, -1.0),
    (32767, 0.0, -1.0),
    (-16384, 0.0, pytest.approx(16384 / 32767)),
    (-(1638 + 15564), 0.05, pytest.approx(15564 / (32767 * 0.95), abs=1e-4)),
])
def test_axis_scaling_matches_joy(raw, deadzone, expected):
    assert scale_axis(raw, deadzone) == expected


def test_state_grows_and_zeroes():
    state = JoystickState(deadzone=0.05)
    events, _ = decode_events(BUTTON_3_DOWN + AXIS_1_UP_FULL)
    assert all(state.apply(e) for e in events)
    assert state.buttons == [0, 0, 0, 1] and state.axes == [0.0, 1.0]
    assert not state.apply(events[0]), "same value again is no change"
    state.zero()
    assert state.buttons == [0, 0, 0, 0] and state.axes == [0.0, 0.0]


def test_params_validated_with_names():
    get = lambda overrides: (lambda name, default: overrides.get(name, default))
    assert JoyParams.from_params(get({})).dev == "/dev/input/js0"
    with pytest.raises(ValueError, match="~deadzone"):
        JoyParams.from_params(get({"deadzone": 0.95}))
    with pytest.raises(ValueError, match="~autorepeat_rate"):
        JoyParams.from_params(get({"autorepeat_rate": -1}))
