"""The mowing plan: perimeter laps, then boustrophedon lanes cell by cell, joined by short
collision-free transits (no ROS).

Pipeline (Fields2Cover's stages, each a function):

1. ``mow_domain``: where the blade disc's *centre* may go - the disc stays inside the cut area,
   the robot's reference point (base_link, ``|cutter offset|`` behind or beside the disc)
   inside the safety zone, and ``obstacle_clearance`` from every occupied cell of the static map.
2. ``perimeter_laps``: ``perimeter_laps`` rings along every outline of the domain (outer edges
   and around islands), each one lane spacing further in, for a clean edge.
3. ``lanes``: parallel lines one cutter diameter minus ``overlap`` apart over what the laps left,
   the first half a spacing inside; the lines are clipped to the domain, so a lane never crosses
   a no-go area or an obstacle.
4. ``decompose``: lanes grouped into cells (boustrophedon decomposition): consecutive lines whose
   lanes overlap one-to-one form a cell that is mown in one zigzag.
5. ``choose_angle`` picks the lane direction with the least turns and length; ``order_cells``
   visits the cells nearest-first and ``TransitRouter`` joins them by shortest paths inside the
   domain.

Every point of the domain ends up within one disc radius of the path (the proof is short: a
point is either within half a spacing of a lane, or the perpendicular to the nearest line leaves
the lane region, so it is within half a spacing of the last lap), hence the swaths cover
``reachable_area`` = the domain grown by the disc radius.
"""
import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, Point, Polygon
from shapely.prepared import prep

from automow_maps.geometry import contains_points, grow, polygons_of, rings_of, shrink, union

# Safety margin kept from the domain's edge by everything the planner emits, against round-off.
EDGE_EPS = 1e-3


class PlanError(ValueError):
    """Nothing can be planned (empty domain, bad parameter)."""


def read_ranged_params(cls, get):
    """Build the parameter dataclass ``cls`` from ``get(name, default)``: each field named in
    ``cls._RANGES`` is read as ``~name``, converted to its default's type and range-checked; errors
    name the parameter."""
    values = {}
    for name, (low, high) in cls._RANGES.items():
        default = getattr(cls, name)
        raw = get("~" + name, default)
        try:
            value = type(default)(raw)
        except (TypeError, ValueError) as e:
            kind = "whole number" if isinstance(default, int) else "number"
            raise ValueError(f"~{name}: expected a {kind}, got {raw!r}") from e
        if not low <= value <= high:
            raise ValueError(f"~{name}: must be in [{low}, {high}], got {value}")
        values[name] = value
    return cls(**values)


@dataclass(frozen=True)
class PlannerParams:
    """path_planner's plan parameters. ``from_params(get)`` reads and validates them."""

    overlap: float = 0.05             # ~overlap [m]: lane spacing = cutter diameter - overlap
    perimeter_laps: int = 1           # ~perimeter_laps: rings along the edges before the lanes
    obstacle_clearance: float = 0.50  # ~obstacle_clearance [m]: base_link to an occupied map cell
    occupied_threshold: int = 65      # ~occupied_threshold: map cells >= this are obstacles
    angle_step_deg: float = 5.0       # ~angle_step_deg [deg]: lane directions tried
    turn_cost_m: float = 2.0          # ~turn_cost_m [m]: a turn costs as much as this much driving
    transit_resolution: float = 0.10  # ~transit_resolution [m]: grid of the transit router
    simplify_tolerance: float = 0.01  # ~simplify_tolerance [m]: lap rings thinned to this
    tracking_margin: float = 0.02     # ~tracking_margin [m]: disc kept this far inside the cut area

    _RANGES = {
        "overlap": (0.0, 1.0), "perimeter_laps": (0, 20), "obstacle_clearance": (0.0, 5.0),
        "occupied_threshold": (1, 100), "angle_step_deg": (0.5, 90.0), "turn_cost_m": (0.0, 100.0),
        "transit_resolution": (0.01, 1.0), "simplify_tolerance": (0.0, 0.5), "tracking_margin": (0.0, 0.5),
    }

    @classmethod
    def from_params(cls, get):
        return read_ranged_params(cls, get)


@dataclass(frozen=True)
class Cutter:
    """The blade disc: diameter and centre in base_link (from rosshaun_description)."""

    diameter: float
    x: float = 0.0
    y: float = 0.0

    @property
    def radius(self) -> float:
        return self.diameter / 2.0

    @property
    def offset(self) -> float:
        return math.hypot(self.x, self.y)

    @classmethod
    def from_dimensions(cls, dims):
        return cls(dims.cutter.diameter, dims.cutter.x, dims.cutter.y)


@dataclass(frozen=True)
class Waypoint:
    """A base_link goal in the map frame; ``kind`` is lap, lane, turn or transit (how the robot
    gets *to* it)."""

    x: float
    y: float
    yaw: float
    kind: str


@dataclass
class Plan:
    waypoints: List[Waypoint]
    disc_path: List[Tuple[float, float]]   # the disc centre's path, vertex by vertex
    domain: object                         # where the disc centre may go
    lane_angle: float                      # [rad] in the map frame
    spacing: float
    n_cells: int
    n_lanes: int

    @property
    def length(self) -> float:
        pts = np.asarray(self.disc_path)
        return float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0


# --- 1. domain -------------------------------------------------------------------------------

def obstacles_from_map(grid, threshold=65):
    """Union of the occupied cells of an OccupancyMap (rosshaun_navigation.occupancy) as polygons."""
    occupied = np.asarray(grid.data) >= threshold
    boxes = []
    res = grid.resolution
    ox, oy, yaw = grid.origin
    c, s = math.cos(yaw), math.sin(yaw)
    for row in np.flatnonzero(occupied.any(axis=1)):
        line = np.concatenate(([0], occupied[row].astype(np.int8), [0]))
        edges = np.flatnonzero(np.diff(line))
        for start, stop in zip(edges[::2], edges[1::2]):
            corners = []
            for mx, my in ((start, row), (stop, row), (stop, row + 1), (start, row + 1)):
                corners.append((ox + c * mx * res - s * my * res, oy + s * mx * res + c * my * res))
            boxes.append(Polygon(corners))
    return union(boxes)


def mow_domain(safety, cut_area, cutter: Cutter, obstacles=None, obstacle_clearance=0.0, tracking_margin=0.0):
    """Where the disc centre may go so that the disc lies ``tracking_margin`` inside
    ``cut_area`` (so small path-following errors do not trip the blade interlock), base_link in
    ``safety`` and base_link ``obstacle_clearance`` away from ``obstacles``, for any heading."""
    domain = shrink(cut_area, cutter.radius + tracking_margin + EDGE_EPS)
    domain = domain.intersection(shrink(safety, cutter.offset + EDGE_EPS))
    if obstacles is not None and not obstacles.is_empty:
        domain = domain.difference(grow(obstacles, obstacle_clearance + cutter.offset + EDGE_EPS))
    domain = union([domain])
    if domain.is_empty:
        raise PlanError("the cut area leaves no room for the blade disc (lawn too small or "
                        "offsets, clearance or cutter too large)")
    return domain


def reachable_area(domain, cutter: Cutter):
    """What the blade can cut at all: every point within one disc radius of the domain."""
    return grow(domain, cutter.radius)


# --- 2. laps ---------------------------------------------------------------------------------

def _thinned(area, tolerance):
    """``area`` with fewer vertices, inside ``area`` and within ``tolerance`` of its outline:
    shrunk by half the tolerance, then simplified by the other half."""
    if tolerance <= 0.0:
        return area
    return union([shrink(area, tolerance / 2).simplify(tolerance / 2, preserve_topology=True)])


def perimeter_laps(domain, spacing, laps, tolerance):
    """The lap rings (lap k along the outlines k spacings inside the domain) and the area left
    for lanes: the inside of the last lap, so the last lap runs exactly along its outline."""
    rings = []
    inner = domain
    lane_area = domain
    for k in range(laps):
        if k > 0:
            inner = shrink(inner, spacing)
        lapped = _thinned(inner, tolerance)
        if lapped.is_empty:
            break
        rings.extend(r for r in rings_of(lapped) if len(r) >= 4)
        lane_area = lapped
    return rings, lane_area


# --- 3. lanes --------------------------------------------------------------------------------

def _rotate(xy, angle):
    c, s = math.cos(angle), math.sin(angle)
    xy = np.asarray(xy, dtype=float)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


def lanes(area, angle, spacing):
    """Lane segments over ``area`` along direction ``angle``: a list per line (in sweep order)
    of (t0, t1) intervals along the lane, with the line's offset ``v``; lines ``spacing`` apart,
    the first half a spacing inside the area. Works in the frame rotated by -angle."""
    if area.is_empty:
        return []
    local = [_rotate(np.asarray(r), -angle) for r in rings_of(area)]
    v_min = min(r[:, 1].min() for r in local)
    v_max = max(r[:, 1].max() for r in local)
    n = int(math.floor((v_max - v_min) / spacing - 0.5)) + 1
    lines = []
    for k in range(max(n, 0)):
        v = v_min + spacing * (k + 0.5)
        if v >= v_max:
            break
        crossings = []
        for r in local:
            y0, y1 = r[:-1, 1], r[1:, 1]
            hit = (y0 > v) != (y1 > v)
            if hit.any():
                x0, x1 = r[:-1, 0][hit], r[1:, 0][hit]
                t = (v - y0[hit]) / (y1[hit] - y0[hit])
                crossings.extend((x0 + t * (x1 - x0)).tolist())
        crossings.sort()
        segs = [(a, b) for a, b in zip(crossings[::2], crossings[1::2]) if b - a > 1e-6]
        lines.append((v, segs))
    return lines


# --- 4. cells --------------------------------------------------------------------------------

def decompose(lines):
    """Boustrophedon cells: each a list of (v, t0, t1) lane segments on consecutive lines."""
    cells = []
    open_cells = {}  # index of a segment on the previous line -> its cell
    prev_segs = []
    for v, segs in lines:
        overlaps = [[j for j, (a, b) in enumerate(prev_segs) if a < t1 and t0 < b] for t0, t1 in segs]
        predecessors_count = {}
        for ov in overlaps:
            for j in ov:
                predecessors_count[j] = predecessors_count.get(j, 0) + 1
        new_open = {}
        for i, (t0, t1) in enumerate(segs):
            ov = overlaps[i]
            if len(ov) == 1 and predecessors_count[ov[0]] == 1 and ov[0] in open_cells:
                cell = open_cells[ov[0]]
            else:
                cell = []
                cells.append(cell)
            cell.append((v, t0, t1))
            new_open[i] = cell
        open_cells = new_open
        prev_segs = segs
    return cells


def _zigzag(cell, reverse_lines, start_right):
    """The disc-centre points of a cell's zigzag in the rotated frame."""
    order = cell[::-1] if reverse_lines else cell
    pts = []
    right = start_right
    for v, t0, t1 in order:
        pts.extend([(t1, v), (t0, v)] if right else [(t0, v), (t1, v)])
        right = not right
    return pts


def _polyline_length(pts):
    pts = np.asarray(pts, dtype=float)
    return float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0


def angle_cost(area, angle, spacing, turn_cost):
    """Estimated cost of mowing ``area`` with lanes along ``angle``: driving (lanes, turns, straight
    hops between cells) plus ``turn_cost`` per lane end."""
    cells = decompose(lanes(area, angle, spacing))
    cost = 0.0
    n_lanes = 0
    last = None
    for cell in cells:
        pts = _zigzag(cell, False, False)
        cost += _polyline_length(pts)
        if last is not None:
            cost += math.hypot(pts[0][0] - last[0], pts[0][1] - last[1])
        last = pts[-1]
        n_lanes += len(cell)
    return cost + turn_cost * 2 * n_lanes


def choose_angle(area, spacing, step_deg, turn_cost):
    """The lane direction in [0, pi) with the least ``angle_cost``; the area's edge directions are
    tried too, as lanes parallel to a long edge usually win."""
    candidates = set(np.round(np.arange(0.0, 180.0, step_deg), 6).tolist())
    for poly in polygons_of(area):
        ring = np.asarray(poly.exterior.coords)
        d = np.diff(ring, axis=0)
        lengths = np.hypot(d[:, 0], d[:, 1])
        for i in np.argsort(lengths)[::-1][:4]:
            candidates.add(round(math.degrees(math.atan2(d[i, 1], d[i, 0])) % 180.0, 6))
    best = min(sorted(candidates), key=lambda deg: angle_cost(area, math.radians(deg), spacing, turn_cost))
    return math.radians(best)


# --- 5. transits -----------------------------------------------------------------------------

class TransitRouter:
    """Shortest paths inside ``domain``: Dijkstra on an 8-connected grid of cells well inside
    it, then shortened by line-of-sight checks against the domain itself."""

    def __init__(self, domain, resolution):
        self._domain = domain
        self._prepared = prep(domain.buffer(EDGE_EPS / 2))
        minx, miny, maxx, maxy = domain.bounds
        self._res = resolution
        self._x0, self._y0 = minx, miny
        self._nx = max(1, int(math.ceil((maxx - minx) / resolution)))
        self._ny = max(1, int(math.ceil((maxy - miny) / resolution)))
        xs = minx + (np.arange(self._nx) + 0.5) * resolution
        ys = miny + (np.arange(self._ny) + 0.5) * resolution
        gx, gy = np.meshgrid(xs, ys)
        safe = shrink(domain, resolution * 0.75)
        self._free = contains_points(safe, gx, gy) if not safe.is_empty else np.zeros(gx.shape, bool)
        self._xy = np.stack([gx.ravel(), gy.ravel()], axis=1)
        self._graph = self._build_graph()

    def _build_graph(self):
        free = self._free
        ny, nx = free.shape
        idx = np.arange(ny * nx).reshape(ny, nx)
        rows, cols, weights = [], [], []
        for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
            a = free[max(0, -dy):ny - max(0, dy), max(0, -dx):nx - max(0, dx)]
            b = free[max(0, dy):ny - max(0, -dy) or None, max(0, dx):nx - max(0, -dx) or None]
            ia = idx[max(0, -dy):ny - max(0, dy), max(0, -dx):nx - max(0, dx)]
            ib = idx[max(0, dy):ny - max(0, -dy) or None, max(0, dx):nx - max(0, -dx) or None]
            # Free centres lie 0.75 cells inside the domain, so the straight edge between two
            # neighbours (diagonals included) stays inside it.
            ok = a & b
            rows.append(ia[ok])
            cols.append(ib[ok])
            weights.append(np.full(int(ok.sum()), math.hypot(dx, dy) * self._res))
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        weights = np.concatenate(weights)
        n = ny * nx
        return csr_matrix((np.concatenate([weights, weights]),
                           (np.concatenate([rows, cols]), np.concatenate([cols, rows]))), shape=(n, n))

    def visible(self, a, b):
        if a == b:
            return self._prepared.contains(Point(a))
        return self._prepared.contains(LineString([a, b]))

    def _nearest_node(self, p):
        free_idx = np.flatnonzero(self._free.ravel())
        if free_idx.size == 0:
            return None
        d = np.hypot(self._xy[free_idx, 0] - p[0], self._xy[free_idx, 1] - p[1])
        for i in free_idx[np.argsort(d)[:50]]:
            if self.visible(tuple(p), tuple(self._xy[i])):
                return int(i)
        return None

    def route(self, a, b):
        """Points from ``a`` to ``b`` inside the domain (both ends included), or None."""
        a, b = tuple(map(float, a)), tuple(map(float, b))
        if self.visible(a, b):
            return [a, b]
        na, nb = self._nearest_node(a), self._nearest_node(b)
        if na is None or nb is None:
            return None
        dist, pred = dijkstra(self._graph, indices=na, return_predecessors=True)
        if not np.isfinite(dist[nb]):
            return None
        chain = [nb]
        while chain[-1] != na:
            chain.append(int(pred[chain[-1]]))
        pts = [a] + [tuple(self._xy[i]) for i in reversed(chain)] + [b]
        return self._shortcut(pts)

    def _shortcut(self, pts):
        out = [pts[0]]
        i = 0
        while i < len(pts) - 1:
            j = len(pts) - 1
            while j > i + 1 and not self.visible(pts[i], pts[j]):
                j -= 1
            out.append(pts[j])
            i = j
        return out


# --- putting it together ---------------------------------------------------------------------

def _to_waypoints(points, kinds, cutter: Cutter):
    """base_link waypoints for the disc path ``points``: at each point the robot faces along one
    of its two segments - a lane if either is one, else the longer - and base = disc - R(yaw) *
    offset, so each lane starts and ends with the disc on its line. The domain was shrunk by
    the offset, so every such base lies in the safety zone."""
    wps = []
    n = len(points)
    for i, (x, y) in enumerate(points):
        candidates = []  # (is a lane, length, direction); kinds[k] is the segment into point k
        if i > 0:
            d = (x - points[i - 1][0], y - points[i - 1][1])
            candidates.append((kinds[i] == "lane", math.hypot(*d), d))
        if i + 1 < n:
            d = (points[i + 1][0] - x, points[i + 1][1] - y)
            candidates.append((kinds[i + 1] == "lane", math.hypot(*d), d))
        dx, dy = max(candidates, key=lambda c: c[:2])[2] if candidates else (1.0, 0.0)
        yaw = math.atan2(dy, dx)
        c, s = math.cos(yaw), math.sin(yaw)
        wps.append(Waypoint(x - (c * cutter.x - s * cutter.y), y - (s * cutter.x + c * cutter.y), yaw, kinds[i]))
    return wps


def _nearest_ring_start(ring, p):
    pts = np.asarray(ring[:-1])
    i = int(np.argmin(np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])))
    return [tuple(q) for q in np.vstack([pts[i:], pts[:i], pts[i:i + 1]])]


def plan_mow(zones_safety, zones_cut, cutter: Cutter, params: PlannerParams = PlannerParams(),
             obstacles=None, start=None):
    """The full plan from the safety zone and cut area (shapely areas), optional obstacle
    polygons (e.g. ``obstacles_from_map``) and the robot's start (disc centre; default: anywhere)."""
    spacing = cutter.diameter - params.overlap
    if spacing <= 0.0:
        raise PlanError(f"~overlap ({params.overlap} m) must be below the cutter diameter ({cutter.diameter} m)")
    domain = mow_domain(zones_safety, zones_cut, cutter, obstacles, params.obstacle_clearance,
                        params.tracking_margin)
    router = TransitRouter(domain, params.transit_resolution)
    rings, lane_area = perimeter_laps(domain, spacing, params.perimeter_laps, params.simplify_tolerance)
    angle = choose_angle(lane_area, spacing, params.angle_step_deg, params.turn_cost_m) if not lane_area.is_empty else 0.0

    path, kinds = [], []

    def go_to(p, kind_if_far):
        """Join the path to point ``p`` by a collision-free transit."""
        if not path:
            path.append(tuple(p))
            kinds.append(kind_if_far)
            return
        route = router.route(path[-1], p)
        if route is None:
            return False
        for q in route[1:]:
            path.append(tuple(q))
            kinds.append(kind_if_far)
        return True

    here = tuple(start) if start is not None else None
    remaining = list(rings)
    while remaining:
        ref = here if here is not None else remaining[0][0]
        ring = min(remaining, key=lambda r: Point(ref).distance(LineString(r)))
        remaining.remove(ring)
        ordered = _nearest_ring_start(ring, ref)
        if go_to(ordered[0], "transit") is False:
            continue
        for q in ordered[1:]:
            path.append(q)
            kinds.append("lap")
        here = path[-1]

    cells = decompose(lanes(lane_area, angle, spacing))
    n_lanes = sum(len(c) for c in cells)
    todo = list(range(len(cells)))
    while todo:
        ref = here if here is not None else tuple(_rotate(_zigzag(cells[todo[0]], False, False)[0], angle))
        options = []
        for ci in todo:
            for rev in (False, True):
                for right in (False, True):
                    pts = _rotate(_zigzag(cells[ci], rev, right), angle)
                    options.append((math.hypot(pts[0][0] - ref[0], pts[0][1] - ref[1]), ci, pts))
        _, ci, pts = min(options, key=lambda o: o[0])
        todo.remove(ci)
        pts = [tuple(p) for p in pts]
        if go_to(pts[0], "transit") is False:
            continue
        for k in range(1, len(pts)):
            kind = "lane" if k % 2 == 1 else "turn"
            if kind == "turn" and not router.visible(path[-1], pts[k]):
                route = router.route(path[-1], pts[k])
                if route is None:
                    break
                for q in route[1:]:
                    path.append(tuple(q))
                    kinds.append("turn")
                continue
            path.append(pts[k])
            kinds.append(kind)
        here = path[-1]

    return Plan(waypoints=_to_waypoints(path, kinds, cutter), disc_path=path, domain=domain,
                lane_angle=angle, spacing=spacing, n_cells=len(cells), n_lanes=n_lanes)


def swaths(disc_path, cutter: Cutter):
    """The area the blade disc sweeps along ``disc_path``."""
    if len(disc_path) < 2:
        return grow(Point(disc_path[0]), cutter.radius) if disc_path else Polygon()
    return grow(LineString(disc_path), cutter.radius)
