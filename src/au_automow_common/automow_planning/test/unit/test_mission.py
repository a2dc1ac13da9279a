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


def _lane_and_u_turn(length, radius):
    """A transit to the origin, a lane east to ``length`` and a U-turn of 12 chords of ``radius``
    ending at (``length``, 2 ``radius``) facing west."""
    import math
    wps = [Waypoint(0.0, 0.0, 0.0, "transit"), Waypoint(length, 0.0, 0.0, "lane")]
    for k in range(1, 12):
        phi = math.pi * k / 12
        wps.append(Waypoint(length + radius * math.sin(phi), radius - radius * math.cos(phi), phi, "turn"))
    return wps + [Waypoint(length, 2 * radius, math.pi, "turn")]


def test_goals_keep_lane_ends_and_corners_and_thin_the_arcs():
    # a lane, a U-turn of 12 short chords, the next lane back, a corner of 90 degrees
    import math
    wps = _lane_and_u_turn(5.0, 0.135)
    wps += [Waypoint(0.0, 0.27, math.pi, "lane"),
            Waypoint(0.0, 0.27, math.pi / 2, "turn"), Waypoint(0.0, 3.0, math.pi / 2, "transit")]
    goals = select_goals(wps, min_spacing=0.4, line_spacing=0.0)
    points = [(g.waypoint.x, g.waypoint.y) for g in goals]
    assert (5.0, 0.0) in points and (0.0, 0.27) in points and points[-1] == (0.0, 3.0)
    assert len(goals) <= 6                                   # the 12 arc points thinned to ~1
    stops = [(g.waypoint.x, g.waypoint.y) for g in goals if g.stop]
    assert stops == [(0.0, 0.27), (0.0, 0.27), (0.0, 3.0)]   # only where it turns on the spot, and the end
    assert not [g for g in goals if g.waypoint.kind == "lane" and (g.waypoint.x, g.waypoint.y) == (5.0, 0.0)][0].stop


def test_straight_legs_get_chained_goals_on_their_line():
    # a lane out and back joined by a U-turn, a spur backed out of, a transit: goals along the
    # lanes every line_spacing (move_base plans straight from wherever the robot is: without
    # them a robot leaving the U-turn beside the lane drove it askew to its end)
    import math
    wps = _lane_and_u_turn(2.0, 0.14)
    wps += [Waypoint(0.0, 0.28, math.pi, "lane"),
            Waypoint(0.0, 0.28, math.pi / 2, "turn"), Waypoint(0.0, 2.28, math.pi / 2, "lane"),
            Waypoint(0.0, 0.28, math.pi / 2, "reverse"), Waypoint(3.0, 0.28, 0.0, "transit")]
    goals = select_goals(wps, min_spacing=0.4, line_spacing=0.4)
    first = [(round(g.waypoint.x, 6), round(g.waypoint.y, 6)) for g in goals if g.waypoint.y == 0.0]
    assert first == [(0.4, 0.0), (0.8, 0.0), (1.2, 0.0), (1.6, 0.0), (2.0, 0.0)]   # none within 0.2 m of the end
    back = [g for g in goals if abs(g.waypoint.y - 0.28) < 1e-9 and 0.0 < g.waypoint.x < 2.0]
    assert [round(g.waypoint.x, 6) for g in back] == [1.6, 1.2, 0.8, 0.4]
    assert all(not g.stop and g.waypoint.kind == "lane" and abs(g.waypoint.yaw - math.pi) < 1e-9 for g in back)
    # a spur (driven in, backed out): line goals on the way in only; the transit none
    spur = [(g.waypoint.kind, round(g.waypoint.y, 6), g.stop) for g in goals if g.waypoint.x == 0.0 and g.waypoint.y > 0.28]
    assert spur == [("lane", 0.68, False), ("lane", 1.08, False), ("lane", 1.48, False), ("lane", 1.88, False),
                    ("lane", 2.28, True)]
    assert not [g for g in goals if abs(g.waypoint.y - 0.28) < 1e-9 and g.waypoint.x > 0.0 and g.waypoint.kind == "transit"
                and g.waypoint.x < 3.0]
    # the stops are those without line goals
    plain = select_goals(wps, min_spacing=0.4, line_spacing=0.0)
    assert [g.waypoint for g in goals if g.stop] == [g.waypoint for g in plain if g.stop]


def test_a_skipped_line_goal_skips_the_rest_of_its_leg():
    from automow_planning.mission import Goal
    goals = [Goal("end0", True), Goal("p1", False, line=True), Goal("p2", False, line=True),
             Goal("p3", False, line=True), Goal("end1", False), Goal("q1", False, line=True), Goal("end2", True)]
    m = Mission(goals, retries=1)
    assert m.report(reached=True) == "next"
    assert m.report(reached=False) == "retry"
    assert m.report(reached=False) == "skip"
    assert m.current().waypoint == "end1" and m.skipped == [1, 2, 3]   # the leg's end is tried next
    assert m.report(reached=True) == "next"
    assert m.report(reached=False) == "retry" and m.report(reached=False) == "skip"
    assert m.current().waypoint == "end2" and m.skipped == [1, 2, 3, 5]
    # a skipped goal that is no line goal skips only itself
    m = Mission([Goal("a", False), Goal("b", False, line=True), Goal("c", True)], retries=0)
    assert m.report(reached=False) == "skip" and m.current().waypoint == "b"


def test_stops_reached_along_a_straight_leg_are_led_past_by_stop_lead():
    # a lane east ending at a turn on the spot, a spur north backed out of, a short leg, the end:
    # move_base is done within xy_goal_tolerance, so each stop reached driving forward along its
    # leg is sent stop_lead further along it (at most half the leg)
    import math
    wps = [Waypoint(0.0, 0.0, 0.0, "transit"), Waypoint(2.0, 0.0, 0.0, "lane"),
           Waypoint(2.0, 0.0, math.pi / 2, "turn"), Waypoint(2.0, 1.5, math.pi / 2, "lane"),
           Waypoint(2.0, 0.5, math.pi / 2, "reverse"), Waypoint(2.1, 0.5, 0.0, "lap")]
    plain = select_goals(wps, line_spacing=0.0)
    led = select_goals(wps, line_spacing=0.0, stop_lead=0.08)
    assert len(led) == len(plain)
    moved = [(g.waypoint.kind, round(g.waypoint.x, 6), round(g.waypoint.y, 6), g.stop)
             for g, p in zip(led, plain) if g.waypoint != p.waypoint]
    assert moved == [("lane", 2.08, 0.0, True),     # the lane's end, eastwards
                     ("lane", 2.0, 1.58, True),     # the spur's end, northwards
                     ("lap", 2.15, 0.5, True)]      # the last, a 0.1 m leg: half of it
    # the turn on the spot and the point backed out to stay where they are; so do the yaws
    assert [g.waypoint.yaw for g in led] == [g.waypoint.yaw for g in plain]
    kept = [g.waypoint for g in led if g.waypoint.kind in ("turn", "reverse")]
    assert kept == [wps[2], wps[4]]


def test_a_lead_the_check_refuses_sends_the_stop_itself():
    import math
    wps = [Waypoint(0.0, 0.0, 0.0, "transit"), Waypoint(2.0, 0.0, 0.0, "lane"),
           Waypoint(2.0, 0.0, math.pi / 2, "turn"), Waypoint(2.0, 1.5, math.pi / 2, "lane")]
    seen = []

    def refuse_northwards(previous, led):
        seen.append((previous, led))
        return led.y <= previous.y

    goals = select_goals(wps, line_spacing=0.0, stop_lead=0.08, lead_ok=refuse_northwards)
    ends = [(round(g.waypoint.x, 6), round(g.waypoint.y, 6)) for g in goals if g.waypoint.kind == "lane"]
    assert ends == [(2.08, 0.0), (2.0, 1.5)]
    assert seen[0][0] == wps[0] and seen[1][0] == wps[2]   # checked from the leg's start
