"""Velocity mux: config parsing (yocs format, thesis listing 4.6) and priority/timeout arbitration."""
import os

import pytest
import yaml

from rosshaun_teleop.mux import IDLE, MuxConfigError, VelocityMux, load_mux_config, parse_mux_config

SHIPPED = os.path.join(os.path.dirname(__file__), "..", "..", "config", "cmd_vel_mux.yaml")


@pytest.fixture
def mux():
    return VelocityMux(load_mux_config(SHIPPED).inputs)


def test_shipped_config_is_the_thesis_listing():
    cfg = load_mux_config(SHIPPED)
    assert cfg.publisher == "cmd_vel"
    assert [(i.name, i.topic, i.timeout, i.priority) for i in cfg.inputs] == [
        ("Navigation stack", "nav_vel", 0.5, 1), ("Keyboard operation", "key_vel", 0.5, 7),
        ("Onboard joystick", "joy_vel", 0.5, 10)]


def test_first_input_takes_control(mux):
    assert mux.active(0.0) == IDLE
    assert mux.offer("Navigation stack", 0.0)
    assert mux.active(0.1) == "Navigation stack"


def test_higher_priority_preempts_and_blocks_lower(mux):
    mux.offer("Navigation stack", 0.0)
    assert mux.offer("Onboard joystick", 0.1)
    assert not mux.offer("Navigation stack", 0.2)
    assert not mux.offer("Keyboard operation", 0.3)
    assert mux.active(0.35) == "Onboard joystick"


def test_timed_out_input_yields(mux):
    mux.offer("Onboard joystick", 0.0)
    assert not mux.offer("Navigation stack", 0.4)
    assert mux.offer("Navigation stack", 0.51), "joystick silent for more than its 0.5 s timeout"
    assert mux.active(0.6) == "Navigation stack"
    assert mux.active(1.2) == IDLE


def test_equal_priority_does_not_steal():
    inputs = parse_mux_config({"subscribers": [
        {"name": "a", "topic": "a", "timeout": 1.0, "priority": 5},
        {"name": "b", "topic": "b", "timeout": 1.0, "priority": 5}], "publisher": "out"}).inputs
    m = VelocityMux(inputs)
    assert m.offer("a", 0.0) and not m.offer("b", 0.5) and m.offer("a", 0.9)


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.pop("publisher"), "'publisher' must be a topic name"),
    (lambda d: d["subscribers"][1].pop("timeout"), "subscribers[1].timeout: missing"),
    (lambda d: d["subscribers"][0].update(priority=-2), "subscribers[0].priority: must be a whole number"),
    (lambda d: d["subscribers"][2].update(timeout=0), "subscribers[2].timeout: must be a number"),
    (lambda d: d["subscribers"][2].update(name="Navigation stack"), "duplicate name"),
    (lambda d: d["subscribers"][0].update(speed=3), "unknown field(s) speed"),
    (lambda d: d.update(subscribers=[]), "non-empty list"),
])
def test_bad_config_names_the_field(mutate, message):
    with open(SHIPPED) as f:
        data = yaml.safe_load(f)
    mutate(data)
    with pytest.raises(MuxConfigError) as err:
        parse_mux_config(data, "mux.yaml")
    assert str(err.value).startswith("mux.yaml") and message in str(err.value)


def test_unreadable_file(tmp_path):
    with pytest.raises(MuxConfigError, match="cannot read"):
        load_mux_config(str(tmp_path / "none.yaml"))
