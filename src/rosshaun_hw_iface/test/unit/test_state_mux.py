"""state_mux: thesis listing A.3 config, priority within timeout, allowed states, bad configs."""
import copy

import pytest

from rosshaun_hw_iface.state_mux import ConfigError, StateMux, parse_config

THESIS = [
    {"name": "ps3", "states": {"reset": True, "start": True, "mow": True, "estop": True}, "timeout": 0.5,
     "priority": 50},
    {"name": "cutter_controller", "states": {"reset": False, "start": False, "mow": True, "estop": False},
     "timeout": 1.5, "priority": 10},
]


def mux():
    return StateMux(parse_config(copy.deepcopy(THESIS)))


def test_thesis_config_parses_with_the_topics_of_each_source():
    ps3, cutter = parse_config(THESIS)
    assert ps3.name == "ps3" and ps3.states == ("reset", "start", "mow", "estop")
    assert ("ps3/start", "start") in ps3.topics()
    assert cutter.states == ("mow",)
    assert cutter.topics() == [("cutter_controller/mow", "mow"), ("cutter_controller/state", "mow")]


def test_lone_source_is_forwarded_with_its_mask_bit():
    m = mux()
    d = m.offer("cutter_controller", "mow", True, 10.0)
    assert d.forwarded and d.mask == 4 and d.values == (("mow", True),)


def test_higher_priority_within_its_timeout_wins():
    m = mux()
    assert m.offer("ps3", "start", True, 10.0).forwarded
    d = m.offer("cutter_controller", "mow", True, 10.4)
    assert not d.forwarded and "ps3" in d.reason
    assert m.suppressed == 1
    # ps3 silent for longer than its 0.5 s timeout: the cutter controller gets through.
    assert m.offer("cutter_controller", "mow", True, 10.51).forwarded


def test_lower_priority_never_blocks_a_higher_one():
    m = mux()
    assert m.offer("cutter_controller", "mow", True, 10.0).forwarded
    assert m.offer("ps3", "mow", False, 10.1).forwarded
    assert m.active(10.1).name == "ps3"


def test_a_source_may_only_request_its_allowed_states():
    m = mux()
    d = m.offer("cutter_controller", "start", True, 1.0)
    assert not d.forwarded and "may not request start" in d.reason
    assert m.refused == 1
    assert m.active(1.0) is None  # a refused request does not take control


def test_estop_passes_whoever_is_in_control():
    config = copy.deepcopy(THESIS)
    config[1]["states"]["estop"] = True
    m = StateMux(parse_config(config))
    m.offer("ps3", "start", True, 1.0)
    assert m.offer("cutter_controller", "estop", True, 1.1).forwarded
    assert not m.offer("cutter_controller", "estop", False, 1.2).forwarded


def test_hardware_reset_releases_control():
    m = mux()
    m.offer("ps3", "start", True, 1.0)
    m.reset()
    assert m.offer("cutter_controller", "mow", True, 1.1).forwarded


def test_unknown_source_is_refused():
    assert not mux().offer("keyboard", "start", True, 0.0).forwarded


@pytest.mark.parametrize("mutate, field", [
    (lambda c: c[0].pop("timeout"), "~topics[0].timeout: missing"),
    (lambda c: c[1].update(timeout=-1), "~topics[1].timeout: expected a number of seconds > 0"),
    (lambda c: c[1].update(priority=1.5), "~topics[1].priority: expected an integer"),
    (lambda c: c[0]["states"].update(dance=True), "~topics[0].states: unknown state(s) dance"),
    (lambda c: c[0]["states"].update(mow="yes"), "~topics[0].states.mow: expected true or false"),
    (lambda c: c[1].update(states={"mow": False}), "~topics[1].states: allows no state"),
    (lambda c: c[1].update(name="/abs"), "~topics[1].name: expected a relative topic name"),
    (lambda c: c[1].update(name="ps3"), "name 'ps3' appears more than once"),
    (lambda c: c[1].update(priority=50), "priority 50 is used by more than one source"),
    (lambda c: c[0].update(prio=3), "~topics[0]: unknown field(s) prio"),
    (lambda c: c.clear(), "~topics: expected a non-empty list"),
])
def test_bad_configs_are_rejected_naming_the_field(mutate, field):
    config = copy.deepcopy(THESIS)
    mutate(config)
    with pytest.raises(ConfigError) as err:
        parse_config(config)
    assert field in str(err.value)
