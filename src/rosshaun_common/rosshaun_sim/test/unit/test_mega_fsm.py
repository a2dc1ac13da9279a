"""The emulated Mega's state machine (rosshaun_hw_iface.mega_fsm) against the shared table, with the
same scenarios the firmware's host tests run against controller.cpp."""
import itertools

import pytest

from rosshaun_hw_iface.mega_fsm import MegaController
from rosshaun_hw_iface.transitions import load_table

TABLE = load_table()


def reach(state):
    mega = MegaController(450)
    if state != "INIT":
        mega.note_sync(0)
        mega.update(0, bumper=False, e_switch=False)
    follow = {"RUN": ["START"], "MOW": ["START", "MOW_ON"], "BLOCKED": ["START", "BUMPER_CLOSED"],
              "ERROR": ["ESTOP"], "SLEEP": ["LINK_LOST"]}
    for event in follow.get(state, []):
        mega.handle(event, False)
    assert mega.state == state
    return mega


@pytest.mark.parametrize("e_switch", [False, True])
def test_every_state_event_pair_follows_the_table(e_switch):
    guards = set() if e_switch else {"E_SWITCH_RELEASED"}
    for state, event in itertools.product(TABLE.states, (e.name for e in TABLE.events)):
        mega = reach(state)
        fired = mega.handle(event, e_switch)
        assert mega.state == TABLE.next_state(state, event, guards), (state, event, e_switch)
        assert fired == TABLE.fires(state, event, guards), (state, event, e_switch)


def test_relays_per_state():
    expected = {"INIT": (False, False), "IDLE": (False, False), "RUN": (True, False), "MOW": (True, True),
                "BLOCKED": (True, False), "ERROR": (False, False), "SLEEP": (False, False)}
    for state in TABLE.states:
        mega = reach(state)
        assert (mega.drive_relay, mega.cutter_relay) == expected[state], state


def test_bumper_in_mow_stops_blade_and_motors_and_only_the_inverse_drives():
    mega = reach("MOW")
    mega.setpoint(2.0, 1.0)
    mega.update(100, bumper=True, e_switch=False)
    assert mega.state == "BLOCKED" and not mega.cutter_relay and mega.command == (0.0, 0.0)
    for left, right in [(2.0, 1.0), (1.0, -1.0), (-1.0, 1.0)]:
        assert not mega.setpoint(left, right) and mega.command == (0.0, 0.0)
    assert mega.setpoint(-1.0, -0.5) and mega.command == (-1.0, -0.5)
    mega.update(150, bumper=False, e_switch=False)
    assert mega.state == "RUN" and mega.command == (0.0, 0.0)


def test_link_watchdog_and_wraparound():
    mega = MegaController(450)
    start = 2 ** 32 - 100
    mega.note_sync(start)
    mega.update(start, False, False)
    mega.handle("START", False)
    mega.setpoint(1.0, 1.0)
    mega.update(200, False, False)
    assert mega.state == "RUN"
    mega.update(350, False, False)  # 450 ms after the sync
    assert mega.state == "SLEEP" and mega.command == (0.0, 0.0) and not mega.drive_relay


def test_e_switch_latches_error_until_reset_with_the_switch_released():
    mega = reach("RUN")
    mega.update(10, bumper=False, e_switch=True)
    assert mega.state == "ERROR"
    accepted, why = mega.request(1, True, False, False, False, e_switch_pressed=True)
    assert not accepted and "e-switch" in why and mega.state == "ERROR"
    mega.update(20, bumper=False, e_switch=False)
    assert mega.state == "ERROR"
    assert mega.request(1, True, False, False, False, e_switch_pressed=False) == (True, "")
    assert mega.state == "IDLE"


def test_request_start_and_mow_together_and_refusals():
    mega = reach("IDLE")
    assert mega.request(2 | 4, False, True, True, False, False) == (True, "")
    assert mega.state == "MOW"
    idle = reach("IDLE")
    accepted, why = idle.request(4, False, False, True, False, False)
    assert not accepted and why


def test_last_event_code():
    mega = reach("RUN")
    mega.handle("MOW_ON", False)
    assert mega.last_event == TABLE.event("MOW_ON").code
