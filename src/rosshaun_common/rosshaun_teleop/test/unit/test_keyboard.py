"""Keyboard teleop and the PS3-pad-on-the-keyboard: keys, release by timeout, button pulses."""
import pytest

from rosshaun_teleop.keyboard import KeyboardConfig, KeyTeleop, PadKeyboard
from rosshaun_teleop.ps3 import DEFAULT_AXES, DEFAULT_BUTTONS


def test_hold_then_release_stops_once():
    k = KeyTeleop(KeyboardConfig(speed=0.2, turn=0.8, key_timeout=0.5))
    assert k.key("w", 0.0) == (0.2, 0.0)
    assert k.tick(0.3) == (0.2, 0.0)
    assert k.key("w", 0.4) == (0.2, 0.0)
    assert k.tick(0.8) == (0.2, 0.0), "repeat at 0.4 keeps it alive"
    assert k.tick(1.0) == (0.0, 0.0), "no repeat for 0.6 s: released"
    assert k.tick(1.1) is None


def test_stop_keys_and_turns():
    k = KeyTeleop()
    assert k.key("a", 0.0) == (0.0, 0.8)
    assert k.key(" ", 0.1) == (0.0, 0.0)
    assert k.key("s", 0.2) is None, "already stopped: nothing to send"
    assert k.key("e", 0.3) == (0.2, -0.8)


def test_speed_steps_are_capped():
    k = KeyTeleop(KeyboardConfig(speed=0.45, max_speed=0.5))
    k.key("w", 0.0)
    assert k.key("+", 0.1)[0] == pytest.approx(0.495)
    assert k.key("+", 0.2)[0] == pytest.approx(0.5)


def test_pad_keyboard_presses_and_releases_buttons():
    pad = PadKeyboard(DEFAULT_BUTTONS, DEFAULT_AXES)
    assert pad.key("2", 0.0)
    assert pad.buttons[DEFAULT_BUTTONS["start"]] == 1
    assert pad.tick(0.1) and pad.buttons[DEFAULT_BUTTONS["start"]] == 0
    assert pad.key("w", 0.2) and pad.axes[DEFAULT_AXES["linear"]] == 1.0
    assert not pad.tick(0.3)
    assert pad.tick(1.0) and pad.axes[DEFAULT_AXES["linear"]] == 0.0
    assert not pad.key("?", 1.1)


def test_every_pad_action_has_a_key():
    from rosshaun_teleop.keyboard import PAD_BUTTON_KEYS

    assert set(PAD_BUTTON_KEYS.values()) == set(DEFAULT_BUTTONS)
