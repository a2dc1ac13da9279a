"""The scripted operator of a mapping drive: what the thesis's operator did with the pad (4.5).

Drive about `inset` m inside the lawn's outline, stop at each corner of that track and press X
(save_pose), close the loop back at the first corner and press L2 (save_maps). The operator
sees the robot, so the drive steers on the robot's true pose (the simulator's ground truth);
the robot itself only gets pad velocities, as from a person. ROS-free: the node feeds poses in
and publishes what `step` returns.
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from shapely.geometry import Polygon

Point = Tuple[float, float]


class RouteError(ValueError):
    """No track fits inside the lawn at the requested inset."""


def inset_track(outline: Sequence[Point], inset: float) -> List[Point]:
    """Corners of the track `inset` m inside `outline` (mitred, so corners stay corners),
    counter-clockwise, without the closing repeat."""
    shrunk = Polygon(outline).buffer(-inset, join_style=2, mitre_limit=10.0)
    if shrunk.is_empty or shrunk.geom_type != "Polygon":
        raise RouteError(f"no single track fits {inset} m inside the lawn")
    ring = list(shrunk.exterior.coords)[:-1]
    if Polygon(ring).exterior.is_ccw is False:
        ring.reverse()
    return [(float(x), float(y)) for x, y in ring]


def start_at_nearest(track: List[Point], position: Point) -> List[Point]:
    """The track rotated so that it begins at the corner nearest `position`."""
    i = min(range(len(track)), key=lambda k: math.dist(track[k], position))
    return track[i:] + track[:i]


@dataclass(frozen=True)
class DriveParams:
    speed: float = 0.2               # m/s on straights (the thesis: slow driving maps best)
    turn_rate: float = 0.3           # rad/s when turning on the spot (fast turns smear the map)
    heading_tolerance: float = 0.15  # rad: turn on the spot above this heading error
    corner_tolerance: float = 0.15   # m: a corner counts as reached this close
    steer_gain: float = 1.5          # rad/s per rad of heading error while driving


@dataclass
class Command:
    linear: float = 0.0
    angular: float = 0.0
    save_pose: bool = False
    save_maps: bool = False
    done: bool = False


class MappingDrive:
    """Goes round `track` once from its first corner back to it, saving each corner on arrival."""

    def __init__(self, track: List[Point], params: DriveParams = DriveParams()):
        if len(track) < 3:
            raise RouteError("a lawn needs at least three corners")
        self.params = params
        self.targets = list(track[1:]) + [track[0]]
        self.index = 0
        self.saved_first = False
        self.finished = False

    @property
    def corners_saved(self) -> int:
        return int(self.saved_first) + min(self.index, len(self.targets) - 1)

    def step(self, x: float, y: float, yaw: float) -> Command:
        p = self.params
        if self.finished:
            return Command(done=True)
        if not self.saved_first:  # the robot starts on the first corner
            self.saved_first = True
            return Command(save_pose=True)
        tx, ty = self.targets[self.index]
        distance = math.hypot(tx - x, ty - y)
        if distance < p.corner_tolerance:
            self.index += 1
            if self.index == len(self.targets):  # back at the first corner: the loop is closed
                self.finished = True
                return Command(save_maps=True, done=True)
            return Command(save_pose=True)
        error = _wrap(math.atan2(ty - y, tx - x) - yaw)
        if abs(error) > p.heading_tolerance:
            return Command(angular=math.copysign(p.turn_rate, error))
        linear = min(p.speed, distance)  # slow into the corner
        return Command(linear=linear, angular=max(-p.turn_rate, min(p.turn_rate, p.steer_gain * error)))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
