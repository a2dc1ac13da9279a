"""ps3_2_cmd's button map, scaling, toggles and dead-man behaviour."""
import pytest

from rosshaun_teleop.ps3 import DEFAULT_BUTTONS, PadConfig, Ps3Mapper

N_AXES, N_BUTTONS = 4, 17


def pad(axes=None, pressed=()):
    a = [0.0] * N_AXES
    for i, v in (axes or {}).items():
        a[i] = v
    b = [0] * N_BUTTONS
    for name in pressed:
        b[DEFAULT_BUTTONS[name]] = 1
    return a, b


def press(mapper, name):
    out = mapper.update(*pad(pressed=[name]))
    mapper.update(*pad())
    return out


def test_thesis_button_numbers():
    assert DEFAULT_BUTTONS == {"reset": 0, "start": 3, "save_maps": 8, "mow": 9, "mapping_mode": 10,
                               "mowing_mode": 11, "estop": 12, "save_pose": 14}


def test_left_stick_scaled_and_dead_man():
    m = Ps3Mapper(PadConfig(scale_linear=0.4, scale_angular=1.5))
    out = m.update(*pad({1: 0.5, 0: -1.0}))
    assert out.velocity == pytest.approx((0.2, -1.5))
    released = m.update(*pad())
    assert released.velocity == (0.0, 0.0), "stick released: one zero"
    assert m.update(*pad()).velocity is None, "then quiet, so the mux hands over"
    assert m.update(*pad({1: 0.02})).velocity is None, "inside the stick deadzone counts as released"


def test_timeout_stops_once():
    m = Ps3Mapper()
    m.update(*pad({1: 1.0}))
    assert m.timeout() == (0.0, 0.0)
    assert m.timeout() is None


def test_start_and_mow_toggle_on_presses_only():
    m = Ps3Mapper()
    assert press(m, "start").states == [("start", True)]
    held = m.update(*pad(pressed=["mow"]))
    assert held.states == [("mow", True)]
    assert m.update(*pad(pressed=["mow"])).states == [], "holding a button is one press"
    m.update(*pad())
    assert press(m, "mow").states == [("mow", False)]
    assert press(m, "start").states == [("start", False)]


def test_stop_also_clears_mow_and_estop_clears_both():
    m = Ps3Mapper()
    press(m, "start")
    press(m, "mow")
    assert press(m, "estop").states == [("estop", True)]
    assert (m.start, m.mow) == (False, False)
    assert press(m, "start").states == [("start", True)]


def test_modes_and_saves():
    m = Ps3Mapper()
    assert press(m, "mapping_mode").mode == "mapping"
    assert press(m, "mowing_mode").mode == "mowing"
    assert press(m, "save_pose").save_pose and press(m, "save_maps").save_maps
    assert press(m, "reset").states == [("reset", True)]


def test_hardware_reset_restarts_toggles():
    m = Ps3Mapper()
    press(m, "start")
    m.hardware_reset()
    assert press(m, "start").states == [("start", True)]


def test_custom_mapping_and_validation():
    get = lambda params: (lambda name, default: params.get(name, default))
    cfg = PadConfig.from_params(get({"buttons": {"start": 7}}))
    assert cfg.buttons["start"] == 7 and cfg.buttons["mow"] == 9
    with pytest.raises(ValueError, match="unknown action"):
        PadConfig.from_params(get({"buttons": {"fly": 1}}))
    with pytest.raises(ValueError, match="share one button"):
        PadConfig.from_params(get({"buttons": {"start": 9}}))
    with pytest.raises(ValueError, match="~axes/linear"):
        PadConfig.from_params(get({"axes": {"linear": -1}}))


def test_short_joy_messages_do_not_crash():
    m = Ps3Mapper()
    out = m.update([0.5], [1])
    assert out.velocity == (0.0, 0.5) and out.states == [("reset", True)], "missing axis 1 reads as 0"
