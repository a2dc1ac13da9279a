"""World files: loading, validation and the compiled geometry the ray caster and physics use.

A world is a YAML file in metres and radians, map frame (x east, y north, REP 103)::

    name: small_lawn                       # required, a word
    description: free text                 # optional
    environment:                           # optional, every field 0..1 unless stated
      outdoor: true                        # grass under the robot (ultrasonic ground echoes)
      sun: 0.6                             # sunlight on the IR sensor
      humidity: 0.3                        # air humidity: ultrasonic false echoes
      wetness: 0.0                         # wet grass: wheel slip
    start_pose: {x: 1.0, y: 1.0, yaw: 0.0} # optional, default the origin
    dock_pose:  {x: 0.5, y: 0.5, yaw: 3.14}# optional
    datum: {latitude: 48.0, longitude: 11.0}   # optional, for GNSS fixes in WGS84
    lawns:                                 # ground areas to mow (polygons, >= 3 points)
      - {name: lawn, polygon: [[0, 0], [6, 0], [6, 4], [0, 4]]}
    no_go:                                 # areas not to mow or drive into (flower beds, pond)
      - {name: bed, kind: flower_bed, polygon: [[...], ...]}
    obstacles:                             # things rays and the robot hit
      - {name: fence_s, type: fence, points: [[-0.3, -0.3], [6.3, -0.3]]}      # open polyline
      - {name: shed, type: wall, polygon: [[...], ...]}                          # closed, solid
      - {name: oak, type: tree, circle: {center: [3, 2], radius: 0.2}}          # circle, solid
      - {name: stones, type: border_stone, points: [...], closed: true, height: 0.1}

Obstacle ``type`` gives defaults for ``height`` [m] and ``surface`` (both may be overridden):
see :data:`OBSTACLE_TYPES`. ``surface`` is one of :data:`SURFACES`; sensor models key on it
(glass and mirror give the IR sensor no return, foliage and bark scatter ultrasound diffusely).

Errors raise :class:`WorldError` naming the file, the object and the reason.
"""
import math
import os
from dataclasses import dataclass, field
from typing import NamedTuple, Optional, Tuple

import numpy as np
import yaml

SURFACES = ("plaster", "wood", "foliage", "bark", "glass", "mirror", "stone", "metal", "fabric")
SURFACE_INDEX = {name: i for i, name in enumerate(SURFACES)}

# type -> (default height [m], default surface)
OBSTACLE_TYPES = {
    "wall": (2.5, "plaster"),
    "fence": (1.2, "wood"),
    "hedge": (1.8, "foliage"),
    "tree": (6.0, "bark"),
    "shrub": (1.0, "foliage"),
    "glass": (2.2, "glass"),
    "mirror": (1.8, "mirror"),
    "border_stone": (0.1, "stone"),
    "furniture": (0.8, "wood"),
}
NO_GO_KINDS = ("flower_bed", "pond", "other")

WORLDS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "worlds")
BUILTIN_WORLDS = ("garden_default", "house_ground_floor", "garden_open", "small_lawn")


class WorldError(ValueError):
    """A world file is unreadable or invalid; the message names the file, the object and the reason."""

    def __init__(self, source: str, obj: str, reason: str):
        self.source, self.obj, self.reason = source, obj, reason
        super().__init__(f"{source}: {obj}: {reason}")


class Pose2D(NamedTuple):
    """A pose in the plane: position [m] and heading [rad] (REP 103)."""
    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class Environment:
    outdoor: bool = True
    sun: float = 0.0
    humidity: float = 0.0
    wetness: float = 0.0


@dataclass(frozen=True)
class Area:
    name: str
    polygon: np.ndarray          # (n, 2), not closed (first point not repeated)
    kind: str = "lawn"


@dataclass(frozen=True)
class Obstacle:
    name: str
    type: str
    height: float
    surface: str
    points: Optional[np.ndarray] = None   # (n, 2) polyline / polygon vertices
    closed: bool = False
    solid: bool = False                   # polygon or circle: inside is occupied
    center: Optional[Tuple[float, float]] = None
    radius: Optional[float] = None

    @property
    def is_circle(self) -> bool:
        return self.center is not None


@dataclass(frozen=True)
class World:
    name: str
    source: str
    description: str
    environment: Environment
    start_pose: Pose2D
    dock_pose: Optional[Pose2D]
    datum: Optional[Tuple[float, float]]      # (latitude, longitude) of the map origin [deg]
    lawns: Tuple[Area, ...]
    no_go: Tuple[Area, ...]
    obstacles: Tuple[Obstacle, ...]
    geometry: "Geometry" = field(repr=False, compare=False, default=None)

    def obstacle(self, name: str) -> Obstacle:
        for o in self.obstacles:
            if o.name == name:
                return o
        raise KeyError(name)

    def bounds(self, margin: float = 1.0) -> Tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of everything in the world plus ``margin`` metres."""
        pts = [a.polygon for a in self.lawns + self.no_go]
        for o in self.obstacles:
            if o.is_circle:
                cx, cy = o.center
                pts.append(np.array([[cx - o.radius, cy - o.radius], [cx + o.radius, cy + o.radius]]))
            else:
                pts.append(o.points)
        pts.append(np.array([[self.start_pose.x, self.start_pose.y]]))
        allp = np.vstack(pts)
        lo, hi = allp.min(axis=0) - margin, allp.max(axis=0) + margin
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


class Geometry:
    """The world's obstacles as flat numpy arrays (segments and circles) for vectorised queries.

    Segments: ``seg_a``, ``seg_b`` (M, 2) endpoints; ``seg_height``, ``seg_surface`` (index into
    SURFACES), ``seg_object`` (index into ``names``). Circles: ``circ_center`` (K, 2),
    ``circ_radius``, ``circ_height``, ``circ_surface``, ``circ_object``. Every obstacle stands on
    the ground (z = 0) up to its height.
    """

    def __init__(self, obstacles):
        seg_a, seg_b, sh, ss, so = [], [], [], [], []
        cc, cr, ch, cs, co = [], [], [], [], []
        self.names = [o.name for o in obstacles]
        for i, o in enumerate(obstacles):
            surf = SURFACE_INDEX[o.surface]
            if o.is_circle:
                cc.append(o.center)
                cr.append(o.radius)
                ch.append(o.height)
                cs.append(surf)
                co.append(i)
                continue
            pts = o.points
            if o.closed:
                pts = np.vstack([pts, pts[:1]])
            for a, b in zip(pts[:-1], pts[1:]):
                seg_a.append(a)
                seg_b.append(b)
                sh.append(o.height)
                ss.append(surf)
                so.append(i)
        self.seg_a = np.array(seg_a, dtype=float).reshape(-1, 2)
        self.seg_b = np.array(seg_b, dtype=float).reshape(-1, 2)
        self.seg_height = np.array(sh, dtype=float)
        self.seg_surface = np.array(ss, dtype=int)
        self.seg_object = np.array(so, dtype=int)
        self.circ_center = np.array(cc, dtype=float).reshape(-1, 2)
        self.circ_radius = np.array(cr, dtype=float)
        self.circ_height = np.array(ch, dtype=float)
        self.circ_surface = np.array(cs, dtype=int)
        self.circ_object = np.array(co, dtype=int)
        self._derive()

    def _derive(self):
        """Per-segment direction and unit normal, computed once for the ray caster."""
        self.seg_e = self.seg_b - self.seg_a
        length = np.hypot(self.seg_e[:, 0], self.seg_e[:, 1])
        self.seg_normal = np.column_stack([-self.seg_e[:, 1], self.seg_e[:, 0]]) / np.maximum(length, 1e-12)[:, None]
        self._taller = {}
        self._without = {}

    def without_surfaces(self, surfaces) -> "Geometry":
        """The sub-geometry without the given surface indices (cached)."""
        key = tuple(sorted(int(s) for s in surfaces))
        sub = self._without.get(key)
        if sub is None:
            sub = self._subset(~np.isin(self.seg_surface, key), ~np.isin(self.circ_surface, key))
            self._without[key] = sub
        return sub

    @property
    def empty(self) -> bool:
        return len(self.seg_a) == 0 and len(self.circ_center) == 0

    def _subset(self, seg_mask, circ_mask) -> "Geometry":
        sub = Geometry.__new__(Geometry)
        sub.names = self.names
        for attr in ("seg_a", "seg_b", "seg_height", "seg_surface", "seg_object"):
            setattr(sub, attr, getattr(self, attr)[seg_mask])
        for attr in ("circ_center", "circ_radius", "circ_height", "circ_surface", "circ_object"):
            setattr(sub, attr, getattr(self, attr)[circ_mask])
        sub._derive()
        return sub

    def near(self, x: float, y: float, radius: float):
        """(sub-geometry of the segments and circles within ``radius`` of (x, y), distance from
        (x, y) to the nearest of all obstacles [m], inf if there are none)."""
        p = np.array([x, y])
        e = self.seg_b - self.seg_a
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.clip(np.einsum("ij,ij->i", p - self.seg_a, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
        closest = self.seg_a + t[:, None] * e
        seg_d = np.hypot(closest[:, 0] - x, closest[:, 1] - y)
        circ_d = np.hypot(self.circ_center[:, 0] - x, self.circ_center[:, 1] - y) - self.circ_radius
        nearest = float(min(seg_d.min(initial=np.inf), circ_d.min(initial=np.inf)))
        return self._subset(seg_d <= radius, circ_d <= radius), nearest

    def taller_than(self, height: float) -> "Geometry":
        """The sub-geometry of obstacles whose top is above ``height`` (cached per height)."""
        key = round(float(height), 6)
        sub = self._taller.get(key)
        if sub is None:
            sub = self._subset(self.seg_height > height, self.circ_height > height)
            self._taller[key] = sub
        return sub


# ------------------------------------------------------------------------------------- parsing

def _num(value, src, obj, fieldname, lo=-math.inf, hi=math.inf, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise WorldError(src, obj, f"{fieldname}: expected a finite number, got {value!r}")
    if positive and value <= 0:
        raise WorldError(src, obj, f"{fieldname}: must be > 0, got {value!r}")
    if not lo <= value <= hi:
        raise WorldError(src, obj, f"{fieldname}: must be in [{lo}, {hi}], got {value!r}")
    return float(value)


def _mapping(value, src, obj, allowed, required=()):
    if not isinstance(value, dict):
        raise WorldError(src, obj, f"expected a mapping, got {type(value).__name__}")
    unknown = set(value) - set(allowed)
    if unknown:
        raise WorldError(src, obj, f"unknown field(s) {', '.join(sorted(map(str, unknown)))}")
    for r in required:
        if r not in value:
            raise WorldError(src, obj, f"missing field '{r}'")
    return value


def _points(value, src, obj, fieldname, min_points):
    if not isinstance(value, list) or len(value) < min_points:
        raise WorldError(src, obj, f"{fieldname}: expected a list of at least {min_points} [x, y] points")
    out = []
    for k, p in enumerate(value):
        if not isinstance(p, (list, tuple)) or len(p) != 2:
            raise WorldError(src, obj, f"{fieldname}[{k}]: expected [x, y], got {p!r}")
        out.append((_num(p[0], src, obj, f"{fieldname}[{k}].x"), _num(p[1], src, obj, f"{fieldname}[{k}].y")))
    arr = np.array(out, dtype=float)
    if np.any(np.all(np.diff(arr, axis=0) == 0, axis=1)):
        raise WorldError(src, obj, f"{fieldname}: repeated consecutive point")
    return arr


def _polygon(value, src, obj):
    arr = _points(value, src, obj, "polygon", 3)
    if np.all(arr[0] == arr[-1]):
        arr = arr[:-1]
        if len(arr) < 3:
            raise WorldError(src, obj, "polygon: needs at least 3 distinct points")
    from shapely.geometry import Polygon

    poly = Polygon(arr)
    if not poly.is_valid or poly.area <= 0:
        raise WorldError(src, obj, "polygon: self-intersecting or of zero area")
    return arr


def _pose(value, src, obj):
    _mapping(value, src, obj, ("x", "y", "yaw"), ("x", "y"))
    return Pose2D(_num(value["x"], src, obj, "x"), _num(value["y"], src, obj, "y"),
                  _num(value.get("yaw", 0.0), src, obj, "yaw"))


def _name(value, src, obj, seen):
    if not isinstance(value, str) or not value or not value.replace("_", "").replace("-", "").isalnum():
        raise WorldError(src, obj, f"name: expected a word of letters, digits, '_' or '-', got {value!r}")
    if value in seen:
        raise WorldError(src, obj, f"name '{value}' is used twice")
    seen.add(value)
    return value


def _list(data, key, src):
    value = data.get(key, [])
    if value is None:
        return []
    if not isinstance(value, list):
        raise WorldError(src, key, f"expected a list, got {type(value).__name__}")
    return value


def _area(entry, src, where, kind_default, seen, kinds=None):
    obj = f"{where} '{entry.get('name', '?')}'" if isinstance(entry, dict) else where
    _mapping(entry, src, obj, ("name", "polygon", "kind"), ("name", "polygon"))
    name = _name(entry["name"], src, obj, seen)
    kind = entry.get("kind", kind_default)
    if kinds is not None and kind not in kinds:
        raise WorldError(src, obj, f"kind: expected one of {', '.join(kinds)}, got {kind!r}")
    return Area(name, _polygon(entry["polygon"], src, obj), kind)


def _obstacle(entry, src, index, seen):
    obj = f"obstacle '{entry.get('name', '?')}'" if isinstance(entry, dict) else f"obstacle #{index}"
    _mapping(entry, src, obj, ("name", "type", "height", "surface", "points", "closed", "polygon", "circle"),
             ("name", "type"))
    name = _name(entry["name"], src, obj, seen)
    otype = entry["type"]
    if otype not in OBSTACLE_TYPES:
        raise WorldError(src, obj, f"type: expected one of {', '.join(OBSTACLE_TYPES)}, got {otype!r}")
    default_height, default_surface = OBSTACLE_TYPES[otype]
    height = _num(entry.get("height", default_height), src, obj, "height", positive=True)
    surface = entry.get("surface", default_surface)
    if surface not in SURFACE_INDEX:
        raise WorldError(src, obj, f"surface: expected one of {', '.join(SURFACES)}, got {surface!r}")
    shapes = [k for k in ("points", "polygon", "circle") if k in entry]
    if len(shapes) != 1:
        raise WorldError(src, obj, "needs exactly one of 'points', 'polygon', 'circle'")
    if "closed" in entry and shapes[0] != "points":
        raise WorldError(src, obj, "'closed' only applies to 'points'")
    if shapes[0] == "circle":
        c = _mapping(entry["circle"], src, obj, ("center", "radius"), ("center", "radius"))
        center = _points([c["center"]], src, obj, "circle.center", 1)[0]
        radius = _num(c["radius"], src, obj, "circle.radius", positive=True)
        return Obstacle(name, otype, height, surface, center=(float(center[0]), float(center[1])),
                        radius=radius, solid=True)
    if shapes[0] == "polygon":
        return Obstacle(name, otype, height, surface, points=_polygon(entry["polygon"], src, obj),
                        closed=True, solid=True)
    closed = entry.get("closed", False)
    if not isinstance(closed, bool):
        raise WorldError(src, obj, f"closed: expected true or false, got {closed!r}")
    pts = _points(entry["points"], src, obj, "points", 3 if closed else 2)
    return Obstacle(name, otype, height, surface, points=pts, closed=closed)


def parse_world(data, source: str = "<dict>") -> World:
    """Validate a parsed world mapping and build a :class:`World` (errors name ``source``)."""
    _mapping(data, source, "world", ("name", "description", "environment", "start_pose", "dock_pose",
                                     "datum", "lawns", "no_go", "obstacles"), ("name",))
    seen = set()
    name = data["name"]
    if not isinstance(name, str) or not name:
        raise WorldError(source, "world", f"name: expected a non-empty string, got {name!r}")
    env_data = _mapping(data.get("environment") or {}, source, "environment",
                        ("outdoor", "sun", "humidity", "wetness"))
    outdoor = env_data.get("outdoor", True)
    if not isinstance(outdoor, bool):
        raise WorldError(source, "environment", f"outdoor: expected true or false, got {outdoor!r}")
    env = Environment(outdoor=outdoor, **{k: _num(env_data.get(k, 0.0), source, "environment", k, 0.0, 1.0)
                                          for k in ("sun", "humidity", "wetness")})
    start = _pose(data["start_pose"], source, "start_pose") if "start_pose" in data else Pose2D(0.0, 0.0, 0.0)
    dock = _pose(data["dock_pose"], source, "dock_pose") if data.get("dock_pose") is not None else None
    datum = None
    if data.get("datum") is not None:
        d = _mapping(data["datum"], source, "datum", ("latitude", "longitude"), ("latitude", "longitude"))
        datum = (_num(d["latitude"], source, "datum", "latitude", -90, 90),
                 _num(d["longitude"], source, "datum", "longitude", -180, 180))
    lawns = tuple(_area(e, source, "lawn", "lawn", seen) for e in _list(data, "lawns", source))
    no_go = tuple(_area(e, source, "no_go", "other", seen, NO_GO_KINDS) for e in _list(data, "no_go", source))
    obstacles = tuple(_obstacle(e, source, i, seen) for i, e in enumerate(_list(data, "obstacles", source)))
    world = World(str(name), source, str(data.get("description", "")), env, start, dock, datum,
                  lawns, no_go, obstacles)
    object.__setattr__(world, "geometry", Geometry(obstacles))
    return world


def load_world(name_or_path: str) -> World:
    """Load a built-in world by name (``garden_default``) or any world file by path."""
    path = name_or_path
    if os.path.sep not in name_or_path and not name_or_path.endswith((".yaml", ".yml")):
        path = os.path.join(WORLDS_DIR, name_or_path + ".yaml")
        if not os.path.exists(path):
            raise WorldError(name_or_path, "world", f"no built-in world of that name; built-in: "
                                                    f"{', '.join(BUILTIN_WORLDS)}")
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise WorldError(path, "world", f"cannot read: {e.strerror}") from e
    except yaml.YAMLError as e:
        raise WorldError(path, "world", f"not valid YAML: {e}") from e
    return parse_world(data, path)


def with_environment(world: World, **changes) -> World:
    """A copy of ``world`` with some environment fields changed (e.g. ``wetness=1.0``)."""
    import dataclasses

    env = dataclasses.replace(world.environment, **changes)
    new = dataclasses.replace(world, environment=env)
    object.__setattr__(new, "geometry", world.geometry)
    return new


def points_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Boolean mask of ``points`` (N, 2) inside ``polygon`` (n, 2), even-odd rule, vectorised."""
    px, py = points[:, 0][:, None], points[:, 1][:, None]
    ax, ay = polygon[:, 0][None, :], polygon[:, 1][None, :]
    bx, by = np.roll(polygon[:, 0], -1)[None, :], np.roll(polygon[:, 1], -1)[None, :]
    straddles = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (py - ay) * (bx - ax) / (by - ay)
    return np.count_nonzero(straddles & (px < x_cross), axis=1) % 2 == 1
