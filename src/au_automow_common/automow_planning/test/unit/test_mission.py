"""Waypoint bookkeeping: retries, skips, pause and resume from where it stopped."""
import pytest

from automow_planning.mission import Mission


def test_reached_goals_advance_to_done():
    m = Mission([1, 2, 3], retries=2)
    assert [m.report(True) for _ in range(3)] == ["next", "next", "done"]
    assert m.finished and m.progress() == 1.0 and m.skipped == []


def test_retry_then_skip_and_report():
    m = Mission([1, 2, 3], retries=2)
    assert [m.report(False) for _ in range(3)] == ["retry", "retry", "skip"]
    assert m.current() == 2 and m.skipped == [0]
    assert m.report(False) == "retry" and m.report(True) == "next"
    assert m.current() == 3


def test_pause_resume_keeps_the_current_goal():
    m = Mission([1, 2, 3], retries=1)
    m.report(True)
    m.report(False)
    m.pause()
    assert m.paused and m.current() == 2
    m.resume()
    assert m.current() == 2 and m.report(False) == "retry"  # attempts restart after a pause


def test_negative_retries_rejected():
    with pytest.raises(ValueError):
        Mission([], retries=-1)
