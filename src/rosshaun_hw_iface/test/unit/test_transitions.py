"""The shared transition table file: it loads, it is complete where it must be, bad files are named."""
import copy

import pytest
import yaml

from rosshaun_hw_iface.transitions import TableError, default_path, load_table, parse_table


@pytest.fixture(scope="module")
def raw():
    with open(default_path()) as f:
        return yaml.safe_load(f)


def test_states_match_controller_state_constants():
    from rosshaun_msgs.msg import ControllerState

    table = load_table()
    for code, name in enumerate(table.states):
        assert getattr(ControllerState, name) == code
    assert ControllerState.NUM_STATES == len(table.states)


def test_every_state_but_error_reaches_error_on_estop():
    table = load_table()
    for state in table.states:
        assert table.next_state(state, "ESTOP", set()) == "ERROR"


def test_error_is_left_only_by_reset_with_the_switch_released():
    table = load_table()
    for event in table.events:
        assert table.next_state("ERROR", event.name, set()) == "ERROR"
    assert [e.name for e in table.events if table.next_state("ERROR", e.name, {"E_SWITCH_RELEASED"}) != "ERROR"] \
        == ["RESET"]


def test_sleep_is_entered_only_by_a_lost_link():
    table = load_table()
    entering = {(row.state, row.event) for row in table.transitions if row.next_state == "SLEEP"}
    assert {event for _, event in entering} == {"LINK_LOST"}


def test_event_names_for_status_codes():
    table = load_table()
    assert table.event_name(0) == "NONE"
    assert table.event_name(table.event("ESTOP").code) == "ESTOP"
    assert table.event_name(200) == "UNKNOWN(200)"


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["transitions"].append(["IDLE", "JUMP", "-", "RUN"]), "transitions[22]: unknown event 'JUMP'"),
    (lambda d: d["transitions"].append(["IDLE", "START", "-", "RUN"]), "transitions[22]: repeats transitions[2]"),
    (lambda d: d["transitions"].append(["IDLE", "START", "-"]), "transitions[22]: expected"),
    (lambda d: d["transitions"].append(["IDLE", "RESET", "DOOR_OPEN", "RUN"]), "unknown guard 'DOOR_OPEN'"),
    (lambda d: d["events"][0].update(code=0), "events[0].code"),
    (lambda d: d["events"][1].update(code=1), "events: codes repeated"),
    (lambda d: d["events"][0].update(satisfied_in=["NAP"]), "events[0].satisfied_in: unknown state(s) NAP"),
    (lambda d: d.update(states=d["states"][::-1]), "states: must be ControllerState's"),
    (lambda d: d.pop("guards"), "guards: missing"),
])
def test_bad_tables_are_rejected_naming_the_field(raw, mutate, field):
    data = copy.deepcopy(raw)
    mutate(data)
    with pytest.raises(TableError) as err:
        parse_table(data, "table.yaml")
    assert field in str(err.value)
    assert str(err.value).startswith("table.yaml: ")


def test_unreadable_file_is_named(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text("states: [\n")
    with pytest.raises(TableError, match="t.yaml: not valid YAML"):
        load_table(str(path))
