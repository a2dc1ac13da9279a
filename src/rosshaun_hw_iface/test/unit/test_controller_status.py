"""Status -> diagnostics levels, the reset button's edge, staleness."""
from rosshaun_hw_iface.controller_status import ERROR, OK, STALE, WARN, ControllerMonitor, StatusFields
from rosshaun_hw_iface.transitions import load_table


def status(state, **fields):
    values = dict(state=state, last_event=0, bumper_left=False, bumper_right=False, e_switch=False,
                  button_start=False, button_reset=False, relay_drive=False, relay_cutter=False, loop_time_us=0,
                  sync_age_ms=0)
    values.update(fields)
    return StatusFields(**values)


def test_levels_per_state():
    m = ControllerMonitor(load_table())
    for code, level in enumerate([WARN, OK, OK, OK, WARN, ERROR, WARN]):
        m.feed(status(code), 0.0)
        assert m.diagnose(0.5)[0] == level, code


def test_stale_without_status_and_before_the_first():
    m = ControllerMonitor(load_table(), stale_after=2.0)
    assert m.diagnose(0.0)[0] == STALE
    m.feed(status(2), 10.0)
    assert m.diagnose(11.9)[0] == OK
    level, message, _ = m.diagnose(12.5)
    assert level == STALE and "RUN" in message


def test_reset_button_reports_only_the_press():
    m = ControllerMonitor(load_table())
    assert not m.feed(status(1), 0.0)
    assert m.feed(status(1, button_reset=True), 0.1)
    assert not m.feed(status(1, button_reset=True), 0.2)
    assert not m.feed(status(1), 0.3)
    assert m.feed(status(1, button_reset=True), 0.4)


def test_values_name_the_last_event_and_unknown_states_are_errors():
    table = load_table()
    m = ControllerMonitor(table)
    m.feed(status(4, last_event=table.event("BUMPER_CLOSED").code, bumper_left=True), 0.0)
    _, message, values = m.diagnose(0.0)
    assert ("last_event", "BUMPER_CLOSED") in values and ("bumper_left", "True") in values
    assert message.startswith("BLOCKED")
    m.feed(status(42), 1.0)
    assert m.diagnose(1.0)[0] == ERROR
