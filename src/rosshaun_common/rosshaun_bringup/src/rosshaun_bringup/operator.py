"""The scripted operator of a mapping drive: what the thesis's operator did with the pad (4.5).

Drive about `inset` m inside the lawn's outline, stop at each corner of that track and press X
(save_pose), close the loop back at the first corner; then drive round each no-go island (flower
bed, pond) `island_offset` m off its edge, starting a no-go polygon and pressing X at its
corners; back at the start press L2 (save_maps). Like a person, the operator steers around
what stands in the way (a shrub on the track, a tree between two islands) and never drives the
mower over an island. The operator sees the robot, so the drive steers on the robot's true pose
(the simulator's ground truth); the robot itself only gets pad velocities, as from a person.
ROS-free: the node feeds poses in and publishes what `step` returns.
"""
import heapq
import math
from dataclasses import dataclass
from typing import List, Sequence, Tuple

from shapely.geometry import LineString, Point as ShapelyPoint, Polygon
from shapely.ops import unary_union
from shapely.prepared import prep

Point = Tuple[float, float]

DEFAULT_INSET = 1.0          # [m] how far inside the lawn's edge the operator drives (thesis 4.5)
DEFAULT_ISLAND_OFFSET = 0.6  # [m] how far off a no-go island's edge the operator drives round it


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
    # The thesis: slow driving maps best. bench/slam's garden route (seeds 0-3) driven at
    # 0.1 m/s and 0.15 rad/s instead of 0.2 and 0.3: SLAM's ATE 0.108 -> 0.078 m (mean; per seed
    # 0.149 / 0.076 / 0.101 / 0.107 -> 0.093 / 0.048 / 0.097 / 0.075), occupied-cell recall
    # 0.53 -> 0.59, more of the trees' trunks in the map (the apple tree's 2 -> 4-7 cells).
    speed: float = 0.1               # m/s on straights
    turn_rate: float = 0.15          # rad/s when turning on the spot (fast turns smear the map)
    heading_tolerance: float = 0.15  # rad: turn on the spot above this heading error
    corner_tolerance: float = 0.15   # m: a corner counts as reached this close
    steer_gain: float = 1.5          # rad/s per rad of heading error while driving


@dataclass
class Command:
    linear: float = 0.0
    angular: float = 0.0
    save_pose: bool = False
    save_maps: bool = False
    start_no_go: bool = False  # begin a no-go polygon (before this step's save_pose)
    done: bool = False


@dataclass(frozen=True)
class Waypoint:
    """A point of the operator's route and what the operator does on arriving there."""

    x: float
    y: float
    action: str = ""  # "" drive on | "corner" press X | "no_go" start a no-go polygon, then X


class MappingDrive:
    """Drives a route of waypoints from the robot's start, doing each waypoint's action on
    arrival, and presses save_maps after the last one. The start counts as the lawn's first
    corner (the robot is placed there)."""

    def __init__(self, route: Sequence[Waypoint], params: DriveParams = DriveParams(), first_corner: bool = True):
        if sum(1 for w in route if w.action == "corner") + int(first_corner) < 3:
            raise RouteError("a lawn needs at least three corners")
        self.params = params
        self.targets = list(route)
        self.index = 0
        self.saved_first = not first_corner
        self.finished = False
        self.corners_saved = 0

    @classmethod
    def around(cls, track: List[Point], params: DriveParams = DriveParams()) -> "MappingDrive":
        """Once round `track` from its first corner back to it, X at every corner."""
        if len(track) < 3:
            raise RouteError("a lawn needs at least three corners")
        route = [Waypoint(x, y, "corner") for x, y in track[1:]] + [Waypoint(*track[0])]
        return cls(route, params)

    @property
    def progress(self) -> float:
        """Share of the route's waypoints reached, 0..1."""
        return 1.0 if self.finished else self.index / len(self.targets)

    def step(self, x: float, y: float, yaw: float) -> Command:
        p = self.params
        if self.finished:
            return Command(done=True)
        if not self.saved_first:  # the robot starts on the first corner
            self.saved_first = True
            self.corners_saved += 1
            return Command(save_pose=True)
        target = self.targets[self.index]
        distance = math.hypot(target.x - x, target.y - y)
        if distance < p.corner_tolerance:
            self.index += 1
            command = Command(save_pose=target.action in ("corner", "no_go"), start_no_go=target.action == "no_go")
            self.corners_saved += int(command.save_pose)
            if self.index == len(self.targets):  # the route is done: save the maps
                self.finished = True
                command.save_maps = command.done = True
            return command
        error = _wrap(math.atan2(target.y - y, target.x - x) - yaw)
        if abs(error) > p.heading_tolerance:
            return Command(angular=math.copysign(p.turn_rate, error))
        linear = min(p.speed, distance)  # slow into the corner
        return Command(linear=linear, angular=max(-p.turn_rate, min(p.turn_rate, p.steer_gain * error)))


def body_radius(dims) -> float:
    """[m] the farthest point of the chassis from base_link: what sweeps round when it turns."""
    c = dims.chassis
    return math.hypot(max(abs(c.x + c.length / 2), abs(c.x - c.length / 2)), c.width / 2)


def obstacle_shapes(world):
    """Everything in `world` the robot must not drive into or over: obstacles of any height
    (fences, walls, trees, border stones) and the no-go areas, as one shapely geometry."""
    shapes = []
    for o in world.obstacles:
        if o.is_circle:
            shapes.append(ShapelyPoint(*o.center).buffer(o.radius, 2))  # an octagon: few graph nodes
        elif o.solid:
            shapes.append(Polygon(o.points))
        elif o.closed:
            shapes.append(LineString([*o.points.tolist(), o.points[0].tolist()]))
        else:
            shapes.append(LineString(o.points))
    shapes += [Polygon(area.polygon) for area in world.no_go]
    return unary_union(shapes)


class RoutePlanner:
    """Shortest collision-free straight-line paths for the robot's centre: a visibility graph
    over the corners of the free region (the lawn shrunk by `clearance`, minus the obstacles
    grown by it)."""

    def __init__(self, lawn: Polygon, obstacles, clearance: float):
        keepout = obstacles.buffer(clearance, 2)  # 2 segments a quarter circle (Shapely 1.8 and 2)
        # simplified (2 cm) so the visibility graph keeps few nodes
        self.free = lawn.buffer(-clearance, join_style=2, mitre_limit=3.0).difference(keepout).simplify(0.02)
        self._free_tolerant = prep(self.free.buffer(1e-3))
        self._nodes = []
        for polygon in getattr(self.free, "geoms", [self.free]):
            for ring in [polygon.exterior, *polygon.interiors]:
                self._nodes += [tuple(c) for c in ring.coords[:-1]]

    def clear(self, a: Point, b: Point) -> bool:
        return self._free_tolerant.contains(LineString([a, b]) if a != b else ShapelyPoint(a))

    def path(self, a: Point, b: Point) -> List[Point]:
        """Points from `a` (exclusive) to `b` (inclusive); RouteError if none exists."""
        if self.clear(a, b):
            return [b]
        for end, name in ((a, "start"), (b, "goal")):
            if not self._free_tolerant.contains(ShapelyPoint(end)):
                raise RouteError(f"the route's {name} {end} is not in free lawn")
        nodes = [a, b] + self._nodes
        best = {0: 0.0}
        previous = {}
        queue = [(0.0, 0)]
        while queue:
            cost, i = heapq.heappop(queue)
            if i == 1:
                break
            if cost > best.get(i, math.inf):
                continue
            for j, node in enumerate(nodes):
                if j == i:
                    continue
                step = math.dist(nodes[i], node)
                if cost + step < best.get(j, math.inf) and self.clear(nodes[i], node):
                    best[j] = cost + step
                    previous[j] = i
                    heapq.heappush(queue, (cost + step, j))
        if 1 not in previous:
            raise RouteError(f"no collision-free way from {a} to {b}")
        out, k = [], 1
        while k != 0:
            out.append(nodes[k])
            k = previous[k]
        return [(float(x), float(y)) for x, y in reversed(out)]


def island_ring(island: Sequence[Point], offset: float) -> List[Point]:
    """Corners of the loop `offset` m round a no-go island (mitred), counter-clockwise."""
    ring = Polygon(island).buffer(offset, join_style=2, mitre_limit=2.0).exterior
    corners = list(ring.coords)[:-1]
    if not ring.is_ccw:
        corners.reverse()
    return [(float(x), float(y)) for x, y in corners]


def mapping_route(world, start: Point, clearance: float, inset: float = DEFAULT_INSET,
                  island_offset: float = DEFAULT_ISLAND_OFFSET) -> Tuple[List[Point], List[Waypoint]]:
    """The operator's mapping drive in `world` from `start` (on the track's first corner):
    returns the lawn track (the corners to record) and the route of waypoints to drive."""
    lawn = Polygon(world.lawns[0].polygon)
    track = start_at_nearest(inset_track(world.lawns[0].polygon.tolist(), inset), start)
    planner = RoutePlanner(lawn, obstacle_shapes(world), clearance)
    route: List[Waypoint] = []

    def drive(to: Point, action: str):
        here = (route[-1].x, route[-1].y) if route else track[0]
        legs = planner.path(here, to)
        route.extend(Waypoint(x, y) for x, y in legs[:-1])
        route.append(Waypoint(*to, action))

    for corner in track[1:]:
        drive(corner, "corner")
    drive(track[0], "")  # the lawn's loop is closed
    for area in world.no_go:
        ring = island_ring(area.polygon.tolist(), island_offset)
        here = (route[-1].x, route[-1].y)
        ring = start_at_nearest(ring, here)
        drive(ring[0], "no_go")
        for corner in ring[1:]:
            drive(corner, "corner")
        drive(ring[0], "")
    if world.no_go:
        drive(track[0], "")  # park where the drive began
    return track, route


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
