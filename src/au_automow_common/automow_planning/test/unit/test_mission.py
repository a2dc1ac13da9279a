"""Waypoint bookkeeping: retries, skips, pause and resume from where it stopped."""
import pytest

from automow_planning.mission import Mission, select_goals
from automow_planning.plan import Waypoint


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


def test_goals_keep_lane_ends_and_corners_and_thin_the_arcs():
    # a lane, a U-turn of 12 short chords, the next lane back, a corner of 90 degrees
    import math
    wps = [Waypoint(0.0, 0.0, 0.0, "transit"), Waypoint(5.0, 0.0, 0.0, "lane")]
    for k in range(1, 12):
        phi = math.pi * k / 12
        wps.append(Waypoint(5.0 + 0.135 * math.sin(phi), 0.135 - 0.135 * math.cos(phi), phi, "turn"))
    wps += [Waypoint(5.0, 0.27, math.pi, "turn"), Waypoint(0.0, 0.27, math.pi, "lane"),
            Waypoint(0.0, 0.27, math.pi / 2, "turn"), Waypoint(0.0, 3.0, math.pi / 2, "transit")]
    goals = select_goals(wps, min_spacing=0.4)
    points = [(g.waypoint.x, g.waypoint.y) for g in goals]
    assert (5.0, 0.0) in points and (0.0, 0.27) in points and points[-1] == (0.0, 3.0)
    assert len(goals) <= 6                                   # the 12 arc points thinned to ~1
    stops = [(g.waypoint.x, g.waypoint.y) for g in goals if g.stop]
    assert stops == [(0.0, 0.27), (0.0, 0.27), (0.0, 3.0)]   # only where it turns on the spot, and the end
    assert not [g for g in goals if g.waypoint.kind == "lane" and (g.waypoint.x, g.waypoint.y) == (5.0, 0.0)][0].stop
