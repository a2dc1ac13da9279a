"""The interface node's repeat filter: repeats of an accepted request are dropped only while the
Mega still reports the state that request left it in, and never for resets, e-stops or refusals."""
import doctest

import pytest

from rosshaun_hw_iface import state_requests
from rosshaun_hw_iface.state_requests import ESTOP, MOW, RESET, START, RepeatFilter, request_key

RUN, MOW_STATE, BLOCKED = 2, 3, 4   # ControllerState values (rosshaun_msgs), as the Mega answers

BLADE_ON = request_key(MOW, False, False, True, False)
BLADE_OFF = request_key(MOW, False, False, False, False)


def accepted(f, key, state, now):
    assert f.should_call(key, state, now)
    f.called(key, True, state_after=MOW_STATE if key == BLADE_ON else RUN, now=now)


def test_module_doctest():
    assert doctest.testmod(state_requests).failed == 0


def test_the_key_ignores_fields_the_mask_does_not_set():
    assert request_key(MOW, True, True, True, True) == (MOW, False, False, True, False)
    assert request_key(START | MOW, False, True, False, False) == (START | MOW, False, True, False, False)


def test_a_20_hz_stream_of_one_decision_reaches_the_mega_once_per_refresh():
    f = RepeatFilter(refresh=1.0)
    accepted(f, BLADE_ON, RUN, 0.0)
    calls = 1
    for i in range(1, 60):          # 3 s at 20 Hz, the Mega reporting MOW
        now = i * 0.05
        if f.should_call(BLADE_ON, MOW_STATE, now):
            f.called(BLADE_ON, True, MOW_STATE, now)
            calls += 1
    assert calls == 3               # t = 0, ~1, ~2 s
    assert f.dropped == 57


def test_a_changed_decision_passes_at_once():
    f = RepeatFilter(refresh=1.0)
    accepted(f, BLADE_ON, RUN, 0.0)
    assert f.should_call(BLADE_OFF, MOW_STATE, 0.05)


def test_a_repeat_passes_once_the_mega_changed_state_on_its_own():
    f = RepeatFilter(refresh=1.0)
    accepted(f, BLADE_ON, RUN, 0.0)
    assert not f.should_call(BLADE_ON, MOW_STATE, 0.1)
    assert f.should_call(BLADE_ON, BLOCKED, 0.2)     # bumper contact: the Mega left MOW


def test_a_repeat_passes_before_the_status_shows_the_new_state():
    f = RepeatFilter(refresh=1.0)
    accepted(f, BLADE_ON, RUN, 0.0)
    assert f.should_call(BLADE_ON, RUN, 0.05)         # status still from before the call
    assert f.should_call(BLADE_ON, None, 0.05)        # or no status at all yet


def test_refused_or_failed_calls_never_make_a_repeat_droppable():
    f = RepeatFilter(refresh=1.0)
    assert f.should_call(BLADE_ON, BLOCKED, 0.0)
    f.called(BLADE_ON, False, None, 0.0)
    assert f.should_call(BLADE_ON, BLOCKED, 0.05)
    accepted(f, BLADE_ON, RUN, 0.1)
    f.called(BLADE_ON, False, None, 0.15)             # a later failure forgets the acceptance
    assert f.should_call(BLADE_ON, MOW_STATE, 0.2)


@pytest.mark.parametrize("mask", [RESET, ESTOP, ESTOP | MOW])
def test_resets_and_estops_always_pass(mask):
    f = RepeatFilter(refresh=1.0)
    key = request_key(mask, True, False, True, True)
    f.called(key, True, state_after=RUN, now=0.0)
    assert f.should_call(key, RUN, 0.05)


def test_refresh_zero_passes_everything_and_negative_is_refused():
    f = RepeatFilter(refresh=0.0)
    accepted(f, BLADE_ON, RUN, 0.0)
    assert f.should_call(BLADE_ON, MOW_STATE, 0.05)
    with pytest.raises(ValueError, match="refresh"):
        RepeatFilter(refresh=-1.0)
