"""``path_planner``'s waypoint bookkeeping (no ROS): which goal is next, retries, skips, pause.

The node sends ``current()`` to move_base, waits up to the waypoint timeout, and reports what
happened; the mission answers what to do next::

    >>> m = Mission(["a", "b"], retries=1)
    >>> m.report(reached=False)
    'retry'
    >>> m.report(reached=False), m.current(), m.skipped
    ('skip', 'b', [0])
"""
import math
from dataclasses import replace
from typing import NamedTuple


class Goal(NamedTuple):
    """A move_base goal: ``stop`` goals must be reached (the robot turns in place or the plan
    ends there); the others only shape a smooth stretch (an arc, a ring) and the next goal is
    sent as soon as the robot is near, so it drives through without stopping."""

    waypoint: object
    stop: bool
    line: bool = False   # a point on a straight leg between two waypoints (``line_spacing``)


def select_goals(waypoints, min_spacing=0.4, corner=0.5, line_spacing=0.4, stop_lead=0.0, lead_ok=None,
                 ring_spacing=None):
    """The plan's waypoints thinned to move_base goals: every stop (a heading change over
    ``corner`` rad, a turn in place on the spot, the end, the end of a leg backed up) and every
    lane end are kept; on smooth
    stretches one point each ``min_spacing`` metres of path, enough for the global planner to
    follow the plan's arcs instead of cutting them. A straight leg (a lane, a lap's edge) longer
    than 1.5 ``line_spacing`` also gets a goal every ``line_spacing`` metres on its line (not on
    transits or legs backed up; 0: none): move_base plans a straight way from wherever the robot
    is to the goal, and the robot leaves a U-turn or a corner's stop goal (within
    xy_goal_tolerance) up to 0.15 m beside the lane, so without them it drove the whole leg
    askew to its end.

    A stop reached driving forward along a straight leg (a lane's or a spur's end, a lap's
    corner) is sent ``stop_lead`` metres further along that leg (at most half the leg): move_base
    declares a goal reached as soon as the robot is within xy_goal_tolerance of it, so a goal at
    the end itself left the robot up to the tolerance short of it, and the strip beyond uncut (a
    spur's end by the lawn's edge, a corner). ``lead_ok(previous waypoint, led waypoint)`` may
    refuse a lead (the body would come too near an obstacle); then the stop itself is sent.

    On a ring spur's arc (waypoints of kind ``ring``, ring.py) the goals are ``ring_spacing``
    apart (default ``min_spacing``): move_base plans straight from the robot to its goal, and
    its global planner's costs bend that way outward, away from the trunk the arc hugs."""
    goals = []
    travelled = 0.0
    n = len(waypoints)
    for i, wp in enumerate(waypoints):
        if i > 0:
            travelled += math.hypot(wp.x - waypoints[i - 1].x, wp.y - waypoints[i - 1].y)
        if i == 0:
            continue  # the robot starts near the first point; it is the way-in of the first stretch
        prev = waypoints[i - 1]
        in_len = math.hypot(wp.x - prev.x, wp.y - prev.y)
        h_in = math.atan2(wp.y - prev.y, wp.x - prev.x)
        stop = i == n - 1
        if not stop:
            nxt = waypoints[i + 1]
            out_len = math.hypot(nxt.x - wp.x, nxt.y - wp.y)
            if out_len < 1e-6 or in_len < 1e-6:
                stop = True   # the robot turns on the spot here
            else:
                h_out = math.atan2(nxt.y - wp.y, nxt.x - wp.x)
                stop = abs(math.atan2(math.sin(h_out - h_in), math.cos(h_out - h_in))) > corner
        # a spur's end and the point it is backed out to (spur.py) are reached, never chained
        stop = stop or wp.kind == "reverse"
        lane_end = wp.kind == "lane"
        if line_spacing > 0 and wp.kind in LINE_KINDS:
            points = _line_points(waypoints[i - 1], wp, line_spacing)
            if points:
                goals.extend(Goal(p, False, line=True) for p in points)
                travelled = math.hypot(wp.x - points[-1].x, wp.y - points[-1].y)
        spacing = ring_spacing if wp.kind == "ring" and ring_spacing is not None else min_spacing
        if stop or lane_end or travelled >= spacing:
            if goals and not stop and not lane_end and _same_pose(goals[-1].waypoint, wp):
                continue
            goal = wp
            if stop and stop_lead > 0.0 and wp.kind in LINE_KINDS and in_len > 1e-6:
                lead = min(stop_lead, 0.5 * in_len)
                led = replace(wp, x=wp.x + lead * math.cos(h_in), y=wp.y + lead * math.sin(h_in))
                if lead_ok is None or lead_ok(prev, led):
                    goal = led
            goals.append(Goal(goal, stop))
            travelled = 0.0
    return goals


LINE_KINDS = ("lane", "lap", "turn")   # legs that get goals on their line (select_goals)


def _line_points(a, b, spacing):
    """Points every ``spacing`` from ``a`` towards ``b`` (short of ``b``), facing along the leg,
    with ``b``'s kind: none on a leg up to 1.5 ``spacing`` long."""
    length = math.hypot(b.x - a.x, b.y - a.y)
    if length <= 1.5 * spacing:
        return []
    yaw = math.atan2(b.y - a.y, b.x - a.x)
    n = int(math.floor(length / spacing - 0.5))
    return [replace(b, x=a.x + (b.x - a.x) * k * spacing / length, y=a.y + (b.y - a.y) * k * spacing / length, yaw=yaw)
            for k in range(1, n + 1)]


def _same_pose(a, b):
    return math.hypot(a.x - b.x, a.y - b.y) < 1e-6


class Mission:
    def __init__(self, waypoints, retries=1):
        if retries < 0:
            raise ValueError(f"retries must be >= 0, got {retries}")
        self.waypoints = list(waypoints)
        self.retries = int(retries)
        self.index = 0
        self.attempts = 0
        self.skipped = []
        self.paused = False

    @property
    def finished(self) -> bool:
        return self.index >= len(self.waypoints)

    def current(self):
        return None if self.finished else self.waypoints[self.index]

    def report(self, reached: bool) -> str:
        """The outcome of the current goal -> 'next', 'retry' (after clearing costmaps), 'skip'
        or 'done'."""
        if self.finished:
            return "done"
        if reached:
            self._advance()
            return "done" if self.finished else "next"
        self.attempts += 1
        if self.attempts <= self.retries:
            return "retry"
        self.skipped.append(self.index)
        self._advance()
        # the rest of a straight leg's line goals go with it: the leg's end is tried next (a
        # blocked lane would otherwise cost every point's timeouts and retries)
        while not self.finished and getattr(self.waypoints[self.index - 1], "line", False) \
                and getattr(self.current(), "line", False):
            self.skipped.append(self.index)
            self._advance()
        return "skip"

    def _advance(self):
        self.index += 1
        self.attempts = 0

    def pause(self):
        """Stop after the current goal is cancelled; the current goal is kept for resume."""
        self.paused = True
        self.attempts = 0

    def resume(self):
        self.paused = False

    def progress(self) -> float:
        return self.index / len(self.waypoints) if self.waypoints else 1.0
