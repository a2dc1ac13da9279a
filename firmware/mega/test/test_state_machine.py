"""The firmware's state machine (controller.cpp, built on the host) against the shared table."""
import itertools

import pytest

# How each state is reached from power-up; every path is itself checked to land where it says.
PATHS = {
    "INIT": [],
    "IDLE": [("sync", 0), ("update", 0)],
    "RUN": [("sync", 0), ("update", 0), ("event", "START")],
    "MOW": [("sync", 0), ("update", 0), ("event", "START"), ("event", "MOW_ON")],
    "BLOCKED": [("sync", 0), ("update", 0), ("event", "START"), ("event", "BUMPER_CLOSED")],
    "ERROR": [("sync", 0), ("update", 0), ("event", "ESTOP")],
    "SLEEP": [("sync", 0), ("update", 0), ("event", "LINK_LOST")],
}


def reach(mega, state):
    answer = mega.reset()
    for kind, arg in PATHS[state]:
        answer = getattr(mega, kind)(arg)
    assert answer["state"] == state
    return answer


def test_paths_cover_every_state(table):
    assert set(PATHS) == set(table.states)


@pytest.mark.parametrize("e_switch", [False, True])
def test_every_state_event_pair_follows_the_table(mega, table, e_switch):
    guards = set() if e_switch else {"E_SWITCH_RELEASED"}
    for state, event in itertools.product(table.states, (e.name for e in table.events)):
        reach(mega, state)
        answer = mega.event(event, e_switch)
        assert answer["state"] == table.next_state(state, event, guards), (state, event, e_switch)
        assert answer["fired"] == str(int(table.fires(state, event, guards))), (state, event, e_switch)


def test_last_event_reports_the_code_of_the_event_that_fired(mega, table):
    reach(mega, "RUN")
    assert int(mega.event("MOW_ON")["event"]) == table.event("MOW_ON").code
    # An event without a row leaves last_event alone.
    assert int(mega.event("START")["event"]) == table.event("MOW_ON").code


def test_relays_per_state(mega, table):
    expected = {"INIT": (0, 0), "IDLE": (0, 0), "RUN": (1, 0), "MOW": (1, 1), "BLOCKED": (1, 0),
                "ERROR": (0, 0), "SLEEP": (0, 0)}
    for state in table.states:
        answer = reach(mega, state)
        assert (int(answer["drive"]), int(answer["cutter"])) == expected[state], state


@pytest.mark.parametrize("state", ["INIT", "IDLE", "ERROR", "SLEEP"])
def test_motors_stay_off_outside_the_driving_states(mega, state):
    reach(mega, state)
    answer = mega.setpoint(1.5, 1.5)
    assert answer["accepted"] == "0"
    assert float(answer["left"]) == 0.0 and float(answer["right"]) == 0.0


@pytest.mark.parametrize("state", ["RUN", "MOW"])
def test_motors_follow_setpoints_in_run_and_mow(mega, state):
    reach(mega, state)
    answer = mega.setpoint(1.25, -0.5)
    assert answer["accepted"] == "1"
    assert float(answer["left"]) == 1.25 and float(answer["right"]) == -0.5


def test_bumper_in_mow_switches_the_blade_off_and_stops_the_motors(mega):
    reach(mega, "MOW")
    mega.setpoint(2.0, 2.0)
    answer = mega.update(100, bumper_right=True)  # one contact is enough
    assert answer["state"] == "BLOCKED"
    assert answer["cutter"] == "0"
    assert float(answer["left"]) == 0.0 and float(answer["right"]) == 0.0


def test_blocked_accepts_only_the_inverse_of_the_last_step_command(mega):
    reach(mega, "RUN")
    mega.setpoint(2.0, 1.0)
    mega.setpoint(0.0, 0.0)  # a stop does not replace the last step command
    assert mega.update(100, bumper_left=True)["state"] == "BLOCKED"
    for left, right in [(2.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (0.5, 0.0)]:
        answer = mega.setpoint(left, right)
        assert answer["accepted"] == "0", (left, right)
        assert float(answer["left"]) == 0.0 and float(answer["right"]) == 0.0
    answer = mega.setpoint(-1.0, -0.5)
    assert answer["accepted"] == "1"
    assert (float(answer["left"]), float(answer["right"])) == (-1.0, -0.5)
    # The last step command stays the one that drove into the obstacle.
    assert mega.setpoint(-2.0, 0.0)["accepted"] == "1"


def test_bumper_opening_returns_to_run_with_the_motors_stopped(mega):
    reach(mega, "RUN")
    mega.setpoint(1.0, 1.0)
    mega.update(100, bumper_left=True)
    mega.setpoint(-1.0, -1.0)
    answer = mega.update(150)
    assert answer["state"] == "RUN"
    assert float(answer["left"]) == 0.0
    assert mega.setpoint(1.0, 1.0)["accepted"] == "1"


def test_link_watchdog_sleeps_only_after_the_timeout(mega):
    mega.reset(450)
    assert mega.update(0)["state"] == "INIT"  # no sync yet: INIT stays
    mega.sync(1000)
    mega.update(1000)
    mega.event("START")
    mega.setpoint(1.0, 1.0)
    assert mega.update(1449)["state"] == "RUN"
    answer = mega.update(1450)
    assert answer["state"] == "SLEEP"
    assert float(answer["left"]) == 0.0 and answer["drive"] == "0"
    mega.sync(2000)
    assert mega.update(2000)["state"] == "IDLE"  # the link back does not restart the motors


def test_link_watchdog_survives_millis_wraparound(mega):
    mega.reset(450)
    start = 2 ** 32 - 100
    mega.sync(start)
    assert mega.update(start)["state"] == "IDLE"
    assert mega.update(200)["state"] == "IDLE"  # 296 ms after the sync, across the wrap
    assert mega.update(400)["state"] == "SLEEP"


def test_e_switch_latches_error_until_reset_with_the_switch_released(mega):
    reach(mega, "RUN")
    assert mega.update(10, e_switch=True)["state"] == "ERROR"
    refused = mega.request(1, reset=True, e_switch=True)
    assert refused["accepted"] == "0" and refused["state"] == "ERROR"
    assert "e-switch" in refused["why"]
    assert mega.update(20)["state"] == "ERROR"  # released, but no reset yet
    assert mega.request(2, start=True)["accepted"] == "0"
    accepted = mega.request(1, reset=True)
    assert accepted["accepted"] == "1" and accepted["state"] == "IDLE"


def test_error_survives_a_lost_link(mega):
    reach(mega, "ERROR")
    assert mega.update(10_000)["state"] == "ERROR"


def test_request_order_allows_start_and_mow_together(mega):
    reach(mega, "IDLE")
    answer = mega.request(2 | 4, start=True, mow=True)
    assert answer["accepted"] == "1" and answer["state"] == "MOW"


def test_request_fields_outside_the_mask_are_ignored(mega):
    reach(mega, "RUN")
    answer = mega.request(4, start=False, mow=True)  # start bit clear: "start=false" is no stop
    assert answer["state"] == "MOW"


def test_repeated_requests_are_accepted(mega):
    reach(mega, "RUN")
    assert mega.request(2, start=True)["accepted"] == "1"
    assert mega.request(4, mow=False)["accepted"] == "1"


def test_mow_refused_when_not_running(mega):
    reach(mega, "IDLE")
    answer = mega.request(4, mow=True)
    assert answer["accepted"] == "0" and answer["state"] == "IDLE"
    assert answer["why"]


def test_software_estop_from_every_state(mega, table):
    for state in table.states:
        if state == "ERROR":
            continue
        reach(mega, state)
        assert mega.request(8, estop=True)["state"] == "ERROR", state
