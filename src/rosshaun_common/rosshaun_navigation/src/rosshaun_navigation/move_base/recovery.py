"""Oscillation detection and the recovery behaviours: clear costmaps, rotate in place, back off.

A recovery is started with the robot's pose and then stepped every control cycle until it says
it is done; it returns the velocity to send meanwhile. The rotate recovery refuses to start, and
stops, when turning in place would sweep the footprint over an obstacle, so the robot does not
spin forever in clutter; the back-off drives straight backwards (the one move the controller's
BLOCKED state accepts after a bumper contact).
"""
import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from .costmap import Costmap


class OscillationDetector:
    """Flags a robot that has not moved ``distance`` metres within ``timeout`` seconds (move_base's
    oscillation_timeout / oscillation_distance; turning in place is no progress). ``timeout`` 0
    disables it."""

    def __init__(self, timeout: float, distance: float):
        self.timeout = timeout
        self.distance = distance
        self._anchor: Optional[Tuple[float, float]] = None
        self._since = 0.0

    def reset(self, now: float, pose=None):
        self._since = now
        self._anchor = None if pose is None else (pose[0], pose[1])

    def update(self, now: float, pose) -> bool:
        """Record ``pose``; True when the robot made progress (moved the distance) just now."""
        if self._anchor is None or math.hypot(pose[0] - self._anchor[0], pose[1] - self._anchor[1]) >= self.distance:
            progressed = self._anchor is not None
            self._anchor = (pose[0], pose[1])
            self._since = now
            return progressed
        return False

    def oscillating(self, now: float) -> bool:
        return self.timeout > 0.0 and now - self._since > self.timeout


@dataclass
class RecoveryStep:
    v: float = 0.0
    w: float = 0.0
    done: bool = False
    note: str = ""            # what happened, for the result text (e.g. "skipped: ...")


class ClearCostmaps:
    """Clear the obstacle layers of both costmaps farther than ``reset_distance`` from the robot
    (move_base's conservative reset; 0 clears everything)."""

    def __init__(self, name, costmaps, reset_distance):
        self.name = name
        self.costmaps = costmaps
        self.reset_distance = reset_distance

    def start(self, now, pose):
        for costmap in self.costmaps:
            costmap.clear_obstacles(around=(pose[0], pose[1]), keep_within=self.reset_distance)
            costmap.update()

    def step(self, now, pose) -> RecoveryStep:
        return RecoveryStep(done=True, note=f"cleared obstacles beyond {self.reset_distance:.2f} m")


class RotateInPlace:
    """One full turn in place, so the scanner sees all around; only where the turn is free."""

    def __init__(self, name, local_costmap: Costmap, speed: float):
        self.name = name
        self.costmap = local_costmap
        self.speed = speed
        self._turned = 0.0
        self._last_yaw = 0.0
        self._blocked = False

    def _sweep_free(self, pose, extent):
        yaws = pose[2] + np.linspace(0.0, extent, max(4, int(abs(extent) / 0.1)))
        poses = np.column_stack([np.full(len(yaws), pose[0]), np.full(len(yaws), pose[1]), yaws])
        return not self.costmap.footprint_collides(poses).any()

    def start(self, now, pose):
        self._turned = 0.0
        self._last_yaw = pose[2]
        self._blocked = not self._sweep_free(pose, 2.0 * math.pi)

    def step(self, now, pose) -> RecoveryStep:
        if self._blocked:
            return RecoveryStep(done=True, note="skipped: an obstacle is within the turning circle")
        self._turned += abs((pose[2] - self._last_yaw + math.pi) % (2.0 * math.pi) - math.pi)
        self._last_yaw = pose[2]
        if self._turned >= 2.0 * math.pi - 0.05:
            return RecoveryStep(done=True, note="turned once in place")
        if not self._sweep_free(pose, 0.5):
            return RecoveryStep(done=True, note=f"stopped after {math.degrees(self._turned):.0f} deg: obstacle")
        return RecoveryStep(w=self.speed)


class BackOff:
    """Drive straight backwards ``distance`` metres, or until the way back is blocked."""

    def __init__(self, name, local_costmap: Costmap, distance: float, speed: float):
        self.name = name
        self.costmap = local_costmap
        self.distance = distance
        self.speed = speed
        self._start = None

    def start(self, now, pose):
        self._start = (pose[0], pose[1])

    def step(self, now, pose) -> RecoveryStep:
        moved = math.hypot(pose[0] - self._start[0], pose[1] - self._start[1])
        if moved >= self.distance:
            return RecoveryStep(done=True, note=f"backed off {moved:.2f} m")
        if self.costmap.reversing_collides(pose, 0.1):
            return RecoveryStep(done=True, note=f"backed off {moved:.2f} m, then the way back was blocked")
        return RecoveryStep(v=-self.speed)
