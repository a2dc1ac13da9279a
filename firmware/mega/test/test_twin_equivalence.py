"""The firmware's controller.cpp (host build) and the emulated Mega's Python twin
(rosshaun_hw_iface.mega_fsm) behave identically on long random sequences of events, loops with
changing inputs, requests and setpoints (fixed seeds)."""
import numpy as np
import pytest

from rosshaun_hw_iface.mega_fsm import MegaController

EVENTS = ["LINK_UP", "LINK_LOST", "START", "STOP", "MOW_ON", "MOW_OFF", "BUMPER_CLOSED", "BUMPER_OPEN", "ESTOP",
          "RESET"]


@pytest.mark.parametrize("seed", range(5))
def test_random_sequences_agree(mega, seed):
    rng = np.random.default_rng(seed)
    twin = MegaController(450)
    mega.reset(450)
    now = 0
    for step in range(600):
        kind = rng.integers(0, 5)
        e_switch = bool(rng.random() < 0.1)
        if kind == 0:
            event = EVENTS[rng.integers(0, len(EVENTS))]
            answer = mega.event(event, e_switch)
            fired = twin.handle(event, e_switch)
            assert answer["fired"] == str(int(fired)), (seed, step)
        elif kind == 1:
            now += int(rng.integers(0, 300))
            if rng.random() < 0.7:
                mega.sync(now)
                twin.note_sync(now)
            bumper = bool(rng.random() < 0.2)
            answer = mega.update(now, bumper_left=bumper, e_switch=e_switch)
            twin.update(now, bumper=bumper, e_switch=e_switch)
        elif kind == 2:
            mask = int(rng.integers(0, 16))
            fields = [bool(v) for v in rng.random(4) < 0.5]
            answer = mega.request(mask, *fields, e_switch=e_switch)
            accepted, why = twin.request(mask, *fields, e_switch_pressed=e_switch)
            assert (answer["accepted"], answer["why"]) == (str(int(accepted)), why), (seed, step)
        else:
            left, right = (float(v) for v in rng.choice([-2.0, -1.0, 0.0, 0.5, 1.5], 2))
            answer = mega.setpoint(left, right)
            assert answer["accepted"] == str(int(twin.setpoint(left, right))), (seed, step)
        assert answer["state"] == twin.state, (seed, step)
        assert int(answer["event"]) == twin.last_event, (seed, step)
        assert (float(answer["left"]), float(answer["right"])) == twin.command, (seed, step)
        assert (answer["drive"], answer["cutter"]) == (str(int(twin.drive_relay)), str(int(twin.cutter_relay)))
