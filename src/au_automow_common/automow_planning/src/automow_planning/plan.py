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
   picks the cells' order and variants with the least joining (U-turns, transits, dead ends
   last) and ``TransitRouter`` joins them by shortest paths inside the domain.

Every point of the domain ends up within one disc radius of the path (the proof is short: a
point is either within half a spacing of a lane, or the perpendicular to the nearest line leaves
the lane region, so it is within half a spacing of the last lap), hence the swaths cover
``reachable_area`` = the domain grown by the disc radius.
"""
import itertools
import math
from dataclasses import dataclass, field
from typing import List, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import nearest_points
from shapely.prepared import prep

from automow_maps.geometry import contains_points, grow, polygons_of, rings_of, shrink, union
from automow_planning.detour import FILLETS, WIDENINGS, bend_on_lane, find_trees, reach
from automow_planning.spur import order_spurs, plan_spurs, uncut_patches
from rosshaun_description.dimensions import load_dimensions

# Safety margin kept from the domain's edge by everything the planner emits, against round-off.
EDGE_EPS = 1e-3
U_TURN_SEGMENTS = 12   # chords of the half circle between two lanes (15 degrees each)
STRAIGHT_EDGE = 0.25   # [m] a lap segment this long (and 3x its neighbour) is an edge, not an arc
MIN_WAYPOINT_GAP = 0.025  # [m] base_link steps shorter than this on a smooth stretch are dropped
CORNER_SPLIT = 0.5     # [rad] a turn sharper than this is a stop to turn in place (see _split_corners)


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

    overlap: float = 0.02             # ~overlap [m]: lane spacing = cutter diameter - overlap
    perimeter_laps: int = 1           # ~perimeter_laps: rings along the edges before the lanes
    body_clearance: float = 0.05      # ~body_clearance [m]: robot outline to an occupied map cell
    occupied_threshold: int = 65      # ~occupied_threshold: map cells >= this are obstacles
    min_obstacle_size: float = 0.0    # ~min_obstacle_size [m]: an isolated map obstacle narrower than this is planned around as a disc this wide on it (0: as mapped)
    angle_step_deg: float = 5.0       # ~angle_step_deg [deg]: lane directions tried
    turn_cost_m: float = 2.0          # ~turn_cost_m [m]: a turn costs as much as this much driving
    transit_resolution: float = 0.10  # ~transit_resolution [m]: grid of the transit router
    simplify_tolerance: float = 0.001  # ~simplify_tolerance [m]: lap rings thinned to this
    tracking_margin: float = 0.001     # ~tracking_margin [m]: disc kept this far inside the cut area
    spur_min_area: float = 0.02        # ~spur_min_area [m^2]: a spur (driven in, backed out) cuts at least this; 0: none
    spur_max_length: float = 3.0       # ~spur_max_length [m]: longest spur (move_base reverses at most its straight_reverse_max_distance)

    _RANGES = {
        "overlap": (0.0, 1.0), "perimeter_laps": (0, 20), "body_clearance": (0.0, 2.0),
        "occupied_threshold": (1, 100), "min_obstacle_size": (0.0, 2.0),
        "angle_step_deg": (0.5, 90.0), "turn_cost_m": (0.0, 100.0),
        "transit_resolution": (0.01, 1.0), "simplify_tolerance": (0.0, 0.5), "tracking_margin": (0.0, 0.5),
        "spur_min_area": (0.0, 100.0), "spur_max_length": (0.1, 20.0),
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
class Footprint:
    """The robot's outline around base_link: the chassis box and the bumper bar (from
    rosshaun_description), as the corners of their union's bounding box."""

    front: float        # [m] furthest point ahead of base_link (bumper face or chassis front)
    rear: float         # [m] furthest point behind base_link (positive)
    half_width: float   # [m] half the widest part across

    @property
    def turn_radius(self) -> float:
        """Radius of the circle the body sweeps turning in place about base_link."""
        return max(math.hypot(self.front, self.half_width), math.hypot(self.rear, self.half_width))

    def overhang(self, cutter: Cutter) -> float:
        """How far the body reaches beyond the blade disc at its nearest side: the closest the
        disc's edge can come to an obstacle the body must not touch."""
        r = cutter.radius
        return min(self.front - (cutter.x + r), self.rear + (cutter.x - r), self.half_width - (abs(cutter.y) + r))

    @classmethod
    def from_dimensions(cls, dims):
        ch = dims.chassis
        return cls(front=max(ch.x + ch.length / 2, dims.bumper.x), rear=ch.length / 2 - ch.x,
                   half_width=max(ch.width / 2, dims.bumper.width / 2))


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
    islands: int = 0                       # rings driven around obstacle islands
    islands_skipped: int = 0               # islands whose hugging ring does not fit
    skipped_cells: List[Tuple[int, float]] = field(default_factory=list)  # (cell, lane area [m^2]) no way reached
    skipped_laps: int = 0                  # lap rings no way reached
    ways_back: List[float] = field(default_factory=list)  # [m] each way back out of a dead end
    fill_passes: int = 0                   # passes over gaps the plan's swaths left (see _gap_fill)
    trees: int = 0                         # small trees the lanes bend round (see detour.py)
    spurs: int = 0                         # straight lanes driven in and backed out (see spur.py)
    ring_spurs: int = 0                    # arcs round a small island driven in and backed out (see ring.py)

    @property
    def skipped_area(self) -> float:
        """[m^2] what the lanes of the skipped cells (or their unreached rest) would have mown."""
        return float(sum(area for _, area in self.skipped_cells))

    @property
    def length(self) -> float:
        pts = np.asarray(self.disc_path)
        return float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0


# --- 1. domain -------------------------------------------------------------------------------

def obstacles_from_map(grid, threshold=65, min_size=0.0):
    """Union of the occupied cells of an OccupancyMap (rosshaun_navigation.occupancy) as polygons.

    With ``min_size``, an isolated obstacle narrower than that (its bounding circle's diameter;
    no other obstacle within ``min_size`` of it) also gets a disc ``min_size`` wide round its
    centre: a trunk the scanner saw from a distance is often one or two cells of its near side in
    the SLAM map, and lanes planned round those cells ran into the real trunk behind them (demo
    session 9: garden_default's apple tree as one cell; move_base stuck beside it, amcl lost in
    the recoveries). An obstacle mapped all round (``_seen_all_round``: a trunk the mapping drive
    circled, a ground-truth map) keeps its cells as mapped: there is no unseen back to guard, and
    the disc would keep the blade off a ring of lawn round it for nothing (small_lawn's tree,
    0.24 m across: 0.08 m more ring, 0.18 m^2 of its 4.8 m^2 cuttable area)."""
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
    obstacles = union(boxes)
    if min_size <= 0 or obstacles.is_empty:
        return obstacles
    blobs = polygons_of(obstacles)
    others = cKDTree(np.array([xy for blob in blobs for xy in blob.exterior.coords]))
    owner = np.concatenate([np.full(len(blob.exterior.coords), i) for i, blob in enumerate(blobs)])
    rows, cols = np.nonzero(occupied)
    mx, my = (cols + 0.5) * res, (rows + 0.5) * res
    cells = cKDTree(np.column_stack((ox + c * mx - s * my, oy + s * mx + c * my)))
    grown = [obstacles]
    for i, blob in enumerate(blobs):
        centre = blob.centroid
        reach = max(Point(xy).distance(centre) for xy in blob.exterior.coords)
        if 2.0 * reach >= min_size:
            continue
        # only where nothing else is mapped within min_size: a shrub or a hedge the scanner saw
        # as scattered cells keeps its cells as mapped (and the gaps between them are no lanes)
        near = others.query_ball_point((centre.x, centre.y), reach + min_size)
        if any(owner[j] != i for j in near):
            continue
        if _seen_all_round(cells.data[cells.query_ball_point((centre.x, centre.y), reach)]):
            continue
        grown.append(centre.buffer(min_size / 2.0, 16))
    return union(grown)


SEEN_ALL_ROUND_CELLS = 6          # fewer occupied cells are a glimpse, whatever their spread
SEEN_ALL_ROUND_MAX_GAP = 120.0    # [deg] the widest bearing with no cell, round the obstacle


def _seen_all_round(centres) -> bool:
    """Whether an obstacle's occupied cell centres (N x 2) surround it: at least
    SEEN_ALL_ROUND_CELLS of them, and from the centre of the circle fitted through them (a
    trunk's middle, whatever part of its outline is mapped; the blob's middle if it is solid) no
    bearing without a cell wider than SEEN_ALL_ROUND_MAX_GAP. The near side alone, at most a half
    circle, leaves 180 deg (less the cells' quantisation) uncovered."""
    if len(centres) < SEEN_ALL_ROUND_CELLS:
        return False
    x, y = centres[:, 0] - centres[:, 0].mean(), centres[:, 1] - centres[:, 1].mean()
    # algebraic (Kasa) circle fit: x^2 + y^2 + D x + E y + F = 0
    (d, e, _), *_ = np.linalg.lstsq(np.column_stack((x, y, np.ones_like(x))), -(x * x + y * y), rcond=None)
    bearings = np.sort(np.degrees(np.arctan2(y + e / 2.0, x + d / 2.0)))
    gaps = np.diff(np.concatenate((bearings, [bearings[0] + 360.0])))
    return bool(gaps.max() <= SEEN_ALL_ROUND_MAX_GAP)


def mow_domain(safety, cut_area, cutter: Cutter, obstacles=None, obstacle_clearance=0.0, tracking_margin=0.0):
    """Where the disc centre may go so that the disc lies ``tracking_margin`` inside
    ``cut_area`` (so small path-following errors do not trip the blade interlock), base_link in
    ``safety`` and base_link ``obstacle_clearance`` away from ``obstacles``, for any heading.
    With ``obstacle_clearance`` = the footprint's turn radius + body clearance the robot can turn
    in place anywhere in it; the ground closer to obstacles is left to ``island_laps``."""
    domain = shrink(cut_area, cutter.radius + tracking_margin + EDGE_EPS)
    domain = domain.intersection(shrink(safety, cutter.offset + EDGE_EPS))
    if obstacles is not None and not obstacles.is_empty:
        domain = domain.difference(grow(obstacles, obstacle_clearance + cutter.offset + EDGE_EPS))
    domain = union([domain])
    if domain.is_empty:
        raise PlanError("the cut area leaves no room for the blade disc (lawn too small or "
                        "offsets, clearance or cutter too large)")
    return domain


def cuttable_area(cut_area, obstacles, cutter: Cutter, footprint: Footprint, body_clearance):
    """The cut area minus the ground the blade cannot physically reach: what no disc lying wholly
    inside the cut area covers (the corners of a round disc in a square corner, strips narrower
    than the disc), and around each map obstacle (a trunk, the shrub) the ring where the body
    keeps ``body_clearance`` and the disc sits under the body at least
    ``footprint.overhang(cutter)`` from its outline (0.08 m at the sides for Rosshaun): that
    ring stays uncut whatever the plan."""
    reachable = union([grow(shrink(cut_area, cutter.radius), cutter.radius)]).intersection(cut_area)
    if obstacles is None or obstacles.is_empty:
        return union([reachable])
    return union([reachable.difference(grow(obstacles, footprint.overhang(cutter) + body_clearance))])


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


# --- 2b. laps around obstacle islands --------------------------------------------------------

def _resampled_ring(ring, step):
    """A closed ring as evenly spaced points about ``step`` apart, counter-clockwise, open (the
    first point not repeated)."""
    ring = LineString(ring)
    n = max(12, int(math.ceil(ring.length / step)))
    pts = np.array([ring.interpolate(ring.length * i / n).coords[0] for i in range(n)])
    x, y = pts[:, 0], pts[:, 1]
    if np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) < 0.0:
        pts = pts[::-1]
    return pts


@dataclass
class IslandLap:
    """One ring of base_link positions around an obstacle island (or an arc of it), and the ways
    to drive it: each option a disc-centre polyline that starts and ends inside the mow domain,
    with the robot's heading at the ring's points."""

    options: List[Tuple[List[Tuple[float, float]], dict]]   # (disc points, {disc point: yaw})
    enclosed: object = None   # an island's outermost ring, if whole: the area inside its disc path
    hull: object = None       # the island's convex hull
    ring: int = 0             # 0: the hugging ring, k: k spacings further out


class _BaseCheck:
    """Where base_link may be: in the safety zone with the body ``clearance`` off every obstacle
    (the body's side, for a robot driving along the ring)."""

    def __init__(self, safety, obstacles, distance):
        self._safety = prep(safety)
        self._obstacles = obstacles
        self._distance = distance

    def _clear(self, geom):
        return self._obstacles.is_empty or self._obstacles.distance(geom) >= self._distance - EDGE_EPS

    def point_ok(self, p):
        return self._safety.contains(Point(p)) and self._clear(Point(p))

    def line_ok(self, a, b):
        line = LineString([a, b])
        return self._safety.contains(line) and self._clear(line)

    def sweep_ok(self, a, b, footprint: Footprint):
        """base_link from ``a`` to ``b`` facing along the way, in the safety zone, with the
        outline the body sweeps ``distance`` off every obstacle (a smooth drive, no turn in
        place: the body's corners do not swing round)."""
        if not self._safety.contains(LineString([a, b])):
            return False
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        if self._obstacles.is_empty or length < 1e-9:
            return self._safety.contains(Point(a))
        c, s = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        corners = [(-footprint.rear, -footprint.half_width), (length + footprint.front, -footprint.half_width),
                   (length + footprint.front, footprint.half_width), (-footprint.rear, footprint.half_width)]
        return self._clear(Polygon([(a[0] + c * u - s * w, a[1] + s * u + c * w) for u, w in corners]))


def island_laps(obstacles, domain, safety, cutter: Cutter, footprint: Footprint, spacing, body_clearance,
                step=0.04):
    """Rings around every map obstacle inside the lawn (a trunk, a shrub) that the mow domain
    keeps away from: ring 0 with the body's side ``body_clearance`` off the obstacle's convex hull,
    further rings one ``spacing`` out each, until the disc meets what the domain reaches. The
    robot turns in place only inside the domain: it enters a ring along the ring's tangent from
    there and leaves along the tangent until back in it (turning in place near the obstacle
    would swing the bumper into it). A ring the safety zone cuts is driven as arcs, each with
    such leads where they exist. Returns (laps, islands without any ring 0 way)."""
    if obstacles is None or obstacles.is_empty:
        return [], 0
    turn_clear = footprint.turn_radius + body_clearance
    domain_reach = turn_clear + cutter.offset - cutter.radius   # nearest ground the domain's disc cuts
    side = footprint.half_width + body_clearance
    n_rings = max(1, int(math.ceil((domain_reach - cutter.radius - side) / spacing - 1e-9)) + 1)
    inner = shrink(domain, 2 * EDGE_EPS)
    inside = prep(shrink(domain, EDGE_EPS))
    check = _BaseCheck(safety, obstacles, side)
    laps, skipped = [], 0
    # Obstacles the body could not pass between (a trunk the SLAM map shows as a few specks)
    # are one island.
    for group in polygons_of(grow(obstacles, side)):
        hull = obstacles.intersection(group).convex_hull
        if not hull.within(safety):
            continue   # walls and fences at the lawn's edge are no islands: the edge laps follow them
        for k in range(n_rings):
            ring = _resampled_ring(grow(hull, side + k * spacing).exterior.coords, step)
            tangents = np.roll(ring, -1, axis=0) - np.roll(ring, 1, axis=0)
            tangents /= np.hypot(tangents[:, 0], tangents[:, 1])[:, None]
            ok = np.array([check.point_ok(p) for p in ring])
            # Out at the turn radius the robot may turn in place on the ring: it hops straight
            # between the ring and the nearest domain point instead of along the tangents.
            leads = (_HopLeads(inner, cutter, check, obstacles, turn_clear)
                     if side + k * spacing >= turn_clear else _TangentLeads(cutter, check, inside))
            if ok.all():
                found = [_closed_tours(ring, tangents, cutter, leads)]
            else:
                # every arc the safety zone leaves is one lap, driven either way
                found = [[tour for order in (run, run[::-1])
                          for tour in [_open_tour(ring[order], tangents[order] * (1 if order is run else -1), cutter,
                                                  leads)] if tour is not None]
                         for run in _true_runs(ok) if len(run) * step >= MIN_ARC]
            found = [options for options in found if options]
            enclosed = Polygon(_discs(ring, tangents, cutter)) if ok.all() and k == n_rings - 1 else None
            laps.extend(IslandLap(options, enclosed, hull, k) for options in found)
            if not found and k == 0:
                skipped += 1
    return laps, skipped


def _true_runs(mask):
    """Index runs of consecutive True in a cyclic boolean array (a run may wrap around)."""
    n = len(mask)
    if mask.all():
        return [list(range(n))]
    start = int(np.flatnonzero(~mask)[0])
    runs, run = [], []
    for j in range(1, n + 1):
        i = (start + j) % n
        if mask[i]:
            run.append(i)
        elif run:
            runs.append(run)
            run = []
    if run:
        runs.append(run)
    return runs


def _discs(base, tangents, cutter):
    return base + cutter.x * tangents + cutter.y * np.stack([-tangents[:, 1], tangents[:, 0]], axis=1)


def _open_tour(base, tangents, cutter, leads):
    """An arc of base points driven in their order, facing along ``tangents``, with the ways in
    and out from ``leads``: (disc points, {disc point: yaw}), or None if there is no way."""
    if len(base) < 3:
        return None
    lead_in = leads.way_in(base[0], tangents[0])
    lead_out = leads.way_out(base[-1], tangents[-1])
    if lead_in is None or lead_out is None:
        return None
    discs = _discs(base, tangents, cutter)
    yaws = {tuple(d): math.atan2(t[1], t[0]) for d, t in zip(discs, tangents)}
    for pts, lead_yaws in (lead_in, lead_out):
        yaws.update(lead_yaws)
    return lead_in[0] + [tuple(d) for d in discs] + lead_out[0], yaws


def _closed_tours(ring, tangents, cutter, leads, candidates=16):
    """Ways to drive a whole ring (counter-clockwise): in at one of ``candidates`` vertices,
    once around, out there again."""
    n = len(ring)
    tours = []
    for i in range(0, n, max(1, n // candidates)):
        order = [(i + j) % n for j in range(n + 1)]
        tour = _open_tour(ring[order], tangents[order], cutter, leads)
        if tour is not None:
            tours.append(tour)
    return tours


def _disc_at(base, heading, cutter):
    return (base[0] + cutter.x * heading[0] - cutter.y * heading[1],
            base[1] + cutter.x * heading[1] + cutter.y * heading[0])


class _TangentLeads:
    """In and out along the ring's tangent, from and to the first point whose disc is in the
    domain (the robot must not turn in place on the ring)."""

    def __init__(self, cutter, check, inside, max_lead=2.0):
        self._cutter, self._check, self._inside, self._max = cutter, check, inside, max_lead

    def _lead(self, base, direction, heading):
        for length in np.arange(0.05, self._max, 0.05):
            p = base + length * direction
            disc = _disc_at(p, heading, self._cutter)
            if not self._check.point_ok(p):
                return None
            if self._inside.contains(Point(disc)):
                return disc if self._check.line_ok(tuple(base), tuple(p)) else None
        return None

    def way_in(self, base, tangent):
        disc = self._lead(base, -tangent, tangent)
        return None if disc is None else ([disc], {})

    def way_out(self, base, tangent):
        disc = self._lead(base, tangent, tangent)
        return None if disc is None else ([disc], {})


class _HopLeads:
    """Straight between the ring point and the nearest domain point, turning in place on the
    ring (allowed where it is at least the turn radius plus clearance off every obstacle)."""

    def __init__(self, inner, cutter, check, obstacles, turn_clear):
        self._inner, self._cutter, self._check = inner, cutter, check
        self._obstacles, self._turn_clear = obstacles, turn_clear

    def _hop(self, base):
        if self._obstacles.distance(Point(base)) < self._turn_clear - EDGE_EPS:
            return None
        q = np.asarray(nearest_points(self._inner, Point(base))[0].coords[0])
        d = base - q
        if np.hypot(*d) < 1e-6:
            return None
        h = d / np.hypot(*d)
        far_base = q - self._cutter.offset * h   # where base_link is with the disc on q
        if not self._check.line_ok(tuple(far_base), tuple(base)):
            return None
        return tuple(q), h

    def way_in(self, base, tangent):
        hop = self._hop(base)
        if hop is None:
            return None
        q, h = hop   # drive from q towards the ring facing h, turn on the ring
        near = _disc_at(base, h, self._cutter)
        return [q, near], {near: math.atan2(h[1], h[0])}

    def way_out(self, base, tangent):
        hop = self._hop(base)
        if hop is None:
            return None
        q, h = hop   # turn on the ring to face away from it, drive to q
        near = _disc_at(base, -h, self._cutter)
        return [near, q], {near: math.atan2(-h[1], -h[0])}


# --- 3. lanes --------------------------------------------------------------------------------

def _rotate(xy, angle):
    c, s = math.cos(angle), math.sin(angle)
    xy = np.asarray(xy, dtype=float)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


def lanes(area, angle, spacing, clip=None):
    """Lane segments over ``area`` along direction ``angle``: a list per line (in sweep order)
    of (t0, t1) intervals along the lane, with the line's offset ``v``; lines at most ``spacing``
    apart (evenly spread over the area's width), the first half a step inside the area. Works in
    the frame rotated by -angle. With ``clip`` the lines are placed over ``area`` but their
    segments are where they cross ``clip`` (a larger area: lanes that run on beyond ``area``)."""
    if area.is_empty:
        return []
    v_local = [_rotate(np.asarray(r), -angle) for r in rings_of(area)]
    v_min = min(r[:, 1].min() for r in v_local)
    v_max = max(r[:, 1].max() for r in v_local)
    local = v_local if clip is None else [_rotate(np.asarray(r), -angle) for r in rings_of(clip)]
    # Lines evenly spread, at most ``spacing`` apart, the outer ones half that inside: so the
    # strip between the last line and the lap around the area is never wider than a spacing.
    n = max(1, int(math.ceil((v_max - v_min) / spacing - 1e-6)))   # a width of n spacings (round-off aside): n lines
    step = (v_max - v_min) / n
    offsets = [v_min + step * (k + 0.5) for k in range(n)]
    lines = []
    for v in offsets:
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

EXTENT_JUMP = 1.0   # [m] a lane end this far beyond or short of the one before starts a new cell


def decompose(lines, jump=EXTENT_JUMP):
    """Boustrophedon cells: each a list of (v, t0, t1) lane segments on consecutive lines. A cell
    also ends where a lane's end jumps by more than ``jump`` from the one before (and by more
    than three times the step before that, so an oblique edge's steady steps do not split): at
    an inner corner of the lawn the zigzag would drive back along the longer lane's overhang to
    reach the next one (8 m in ``garden_default``); as cells of their own the order search
    joins them where they fit."""
    cells = []
    open_cells = {}  # index of a segment on the previous line -> its cell
    prev_steps = {}  # index of a segment on the previous line -> how its ends moved from the one before
    prev_segs = []
    for v, segs in lines:
        overlaps = [[j for j, (a, b) in enumerate(prev_segs) if a < t1 and t0 < b] for t0, t1 in segs]
        predecessors_count = {}
        for ov in overlaps:
            for j in ov:
                predecessors_count[j] = predecessors_count.get(j, 0) + 1
        new_open, new_steps = {}, {}
        for i, (t0, t1) in enumerate(segs):
            ov = overlaps[i]
            cell = None
            if len(ov) == 1 and predecessors_count[ov[0]] == 1:
                p0, p1 = prev_segs[ov[0]]
                new_steps[i] = (abs(t0 - p0), abs(t1 - p1))
                before = prev_steps.get(ov[0], (None, None))
                abrupt = any(d > jump and (b is None or d > 3.0 * b) for d, b in zip(new_steps[i], before))
                if ov[0] in open_cells and not abrupt:
                    cell = open_cells[ov[0]]
            if cell is None:
                cell = []
                cells.append(cell)
            cell.append((v, t0, t1))
            new_open[i] = cell
        open_cells, prev_steps = new_open, new_steps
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


def angle_cost(area, angle, spacing, turn_cost, bridge_area=None):
    """Estimated cost of mowing ``area`` with lanes along ``angle``: driving (lanes, turns, straight
    hops from each cell to the nearest cell not yet mown, each cell in the variant that starts
    nearest) plus ``turn_cost`` per lane end; lines joined across gaps inside ``bridge_area``
    (see ``_bridged``) as the plan joins them. (The cells in the order the decomposition found
    them made the hops a matter of chance: 33 to 88 m for lane directions 5 degrees apart.)"""
    lines = lanes(area, angle, spacing)
    if bridge_area is not None:
        lines = _bridged(lines, bridge_area, angle)
    cells = decompose(lines)
    if not cells:
        return 0.0
    variants = [[_zigzag(cell, rev, right) for rev in (False, True) for right in (False, True)] for cell in cells]
    cost = sum(_polyline_length(v[0]) for v in variants)
    n_lanes = sum(len(cell) for cell in cells)
    left = set(range(1, len(cells)))
    last = variants[0][0][-1]
    while left:
        hop, ci, vi = min((math.hypot(v[0][0] - last[0], v[0][1] - last[1]), ci, vi)
                          for ci in left for vi, v in enumerate(variants[ci]))
        cost += hop
        last = variants[ci][vi][-1]
        left.discard(ci)
    return cost + turn_cost * 2 * n_lanes


def choose_angle(area, spacing, step_deg, turn_cost, bridge_area=None):
    """The lane direction in [0, pi) with the least ``angle_cost``; the area's edge directions are
    tried too, as lanes parallel to a long edge usually win."""
    candidates = set(np.round(np.arange(0.0, 180.0, step_deg), 6).tolist())
    for poly in polygons_of(area):
        ring = np.asarray(poly.exterior.coords)
        d = np.diff(ring, axis=0)
        lengths = np.hypot(d[:, 0], d[:, 1])
        for i in np.argsort(lengths)[::-1][:4]:
            candidates.add(round(math.degrees(math.atan2(d[i, 1], d[i, 0])) % 180.0, 6))
    best = min(sorted(candidates), key=lambda deg: angle_cost(area, math.radians(deg), spacing, turn_cost, bridge_area))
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
        self._tree = None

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

    def _nodes_near(self, points):
        """The free grid node nearest each point, if in line of sight (else -1), and the
        distance to it: for estimates (``_nearest_node`` looks further)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        free_idx = np.flatnonzero(self._free.ravel())
        if free_idx.size == 0 or len(pts) == 0:
            return np.full(len(pts), -1), np.full(len(pts), np.inf)
        if self._tree is None:
            self._tree = cKDTree(self._xy[free_idx])
        k = min(4, free_idx.size)
        gaps, near = self._tree.query(pts, k=k)
        gaps, near = gaps.reshape(len(pts), k), near.reshape(len(pts), k)
        nodes, gap = np.full(len(pts), -1), np.full(len(pts), np.inf)
        for i, p in enumerate(pts):
            for g, j in zip(gaps[i], near[i]):
                if self.visible(tuple(p), tuple(self._xy[free_idx[j]])):
                    nodes[i], gap[i] = free_idx[j], g
                    break
        return nodes, gap

    def costs(self, sources, targets):
        """Estimated transit lengths from each of ``sources`` to each of ``targets`` (a matrix;
        inf where no way is found): the straight line where it stays inside the domain, else
        the grid's shortest path plus the hops on and off it. One Dijkstra from all sources."""
        sources = [tuple(map(float, p)) for p in sources]
        targets = [tuple(map(float, p)) for p in targets]
        out = np.full((len(sources), len(targets)), np.inf)
        if not sources or not targets:
            return out
        ns, gs = self._nodes_near(sources)
        nt, gt = self._nodes_near(targets)
        ok = ns >= 0
        if ok.any() and (nt >= 0).any():
            dist = dijkstra(self._graph, indices=ns[ok])
            grid = np.full((len(sources), len(targets)), np.inf)
            grid[ok] = dist[:, np.maximum(nt, 0)] + gs[ok][:, None] + gt[None, :]
            grid[:, nt < 0] = np.inf
            out = grid
        src, dst = np.asarray(sources), np.asarray(targets)
        straight = np.hypot(src[:, None, 0] - dst[None, :, 0], src[:, None, 1] - dst[None, :, 1])
        # the grid's 8 directions make a path up to 8 % longer than the straight line: look for
        # a line of sight only where that could matter
        for i, j in zip(*np.nonzero(~(out <= 1.09 * straight + 2 * self._res))):
            if self.visible(sources[i], targets[j]):
                out[i, j] = straight[i, j]
        return out

    def distances_to(self, p, points):
        """Estimated transit length from each of ``points`` to ``p`` (inf if none), from one
        Dijkstra search out of ``p``."""
        p = tuple(map(float, p))
        (n_p,), (g_p,) = self._nodes_near([p])
        nodes, gaps = self._nodes_near(points)
        if n_p < 0:
            nodes[:] = -1
            n_p = 0
        dist = dijkstra(self._graph, indices=int(n_p))
        est = dist[np.maximum(nodes, 0)] + gaps + g_p
        est[nodes < 0] = np.inf
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        straight = np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])
        for i in np.flatnonzero(straight < est):
            if self.visible(tuple(pts[i]), tuple(p)):
                est[i] = straight[i]
        return est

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


DEAD_END_COST = 1e4   # [m] what order_cells counts for a join no transit makes
WAY_BACK_TRIES = 8   # earlier path vertices (best estimate first) a dead end's way back tries


class _FallbackRouter:
    """Routes in the mowing domain, else in the looser ``transit_domain`` (built on first need).

    The mowing domain keeps the turning circle off every obstacle, so a passage between an
    island and the lawn's edge that the robot drives through straight can split it in two; the
    lawn beyond would otherwise be unreachable and its cells dropped from the plan."""

    def __init__(self, strict, make_loose):
        self._strict, self._make_loose, self._loose = strict, make_loose, None

    def _loose_router(self):
        if self._loose is None:
            self._loose = self._make_loose()
        return self._loose

    def route(self, a, b):
        found = self._strict.route(a, b)
        if found is not None:
            return found
        return self._loose_router().route(a, b)

    def costs(self, sources, targets):
        """``TransitRouter.costs`` in the mowing domain, in the looser one where that finds none."""
        out = self._strict.costs(sources, targets)
        rows = np.flatnonzero(~np.isfinite(out).all(axis=1))
        if rows.size:
            loose = self._loose_router().costs([sources[i] for i in rows], targets)
            out[rows] = np.where(np.isfinite(out[rows]), out[rows], loose)
        return out

    def distances_to(self, p, points):
        out = self._strict.distances_to(p, points)
        if not np.isfinite(out).all():
            out = np.minimum(out, self._loose_router().distances_to(p, points))
        return out


def transit_domain(safety, cutter: Cutter, obstacles, footprint: Footprint, body_clearance):
    """Where the disc centre may go on a transit: base_link (within a cutter offset of the disc)
    in the safety zone and the body's half width plus ``body_clearance`` off every obstacle,
    as when driving past it; move_base turns in place only where its costmap allows."""
    domain = shrink(safety, cutter.offset + EDGE_EPS)
    if obstacles is not None and not obstacles.is_empty:
        domain = domain.difference(grow(obstacles, footprint.half_width + body_clearance + cutter.offset + EDGE_EPS))
    return union([domain])


# --- putting it together ---------------------------------------------------------------------

def _split_corners(points, kinds, threshold, fixed_yaw):
    """Every vertex where the path turns by more than ``threshold`` twice: the robot stops there
    and turns in place, and ``_to_waypoints`` places it once for the way in and once for the way
    out, so the disc is on both segments' lines (not cutting the corner short). At a convex
    corner of the lawn's edge the short hop between the two swings the disc out of the cut area
    (the blade interlock stops it for that moment); base_link stays within one cutter offset of
    the corner, inside the safety zone. A vertex with a transit on either side is not split:
    the robot turns there once (see ``_to_waypoints``). Vertices in ``fixed_yaw`` (path index
    -> heading: it is known) stay as they are. Returns the points, their kinds and
    ``fixed_yaw`` re-indexed."""
    out_pts, out_kinds = points[:1], kinds[:1]
    out_yaw = {0: fixed_yaw[0]} if 0 in fixed_yaw else {}
    for i in range(1, len(points)):
        if i in fixed_yaw:
            out_yaw[len(out_pts)] = fixed_yaw[i]
        out_pts.append(points[i])
        out_kinds.append(kinds[i])
        if i + 1 >= len(points):
            continue
        a, b, c = points[i - 1], points[i], points[i + 1]
        if i in fixed_yaw or a == b or b == c or "transit" in (kinds[i], kinds[i + 1]):
            continue   # on a transit's side the disc need not be on the line: one turn in place
        h0, h1 = math.atan2(b[1] - a[1], b[0] - a[0]), math.atan2(c[1] - b[1], c[0] - b[0])
        if abs(math.atan2(math.sin(h1 - h0), math.cos(h1 - h0))) > threshold:
            out_pts.append(points[i])
            out_kinds.append("turn")
    return out_pts, out_kinds, out_yaw


def _without_crowding(waypoints, disc_path, min_gap=MIN_WAYPOINT_GAP):
    """The waypoints (and their disc points) without those whose base_link lies within
    ``min_gap`` of the one before on a smooth stretch: where a ring's points crowd (the disc
    ahead of the axle on a bend), such a centimetre-long step turns the path's heading by more
    than a stop's threshold and the robot would stop and turn there. Corners (a point placed
    twice) and the last point stay."""
    keep_w, keep_d = waypoints[:1], disc_path[:1]
    for i in range(1, len(waypoints)):
        wp, prev = waypoints[i], keep_w[-1]
        corner = disc_path[i] == disc_path[i - 1] or (i + 1 < len(disc_path) and disc_path[i + 1] == disc_path[i])
        if (i + 1 < len(waypoints) and not corner and wp.kind == waypoints[i + 1].kind
                and math.hypot(wp.x - prev.x, wp.y - prev.y) < min_gap):
            continue
        keep_w.append(wp)
        keep_d.append(disc_path[i])
    return keep_w, keep_d


def _to_waypoints(points, kinds, cutter: Cutter, fixed_yaw=None):
    """base_link waypoints for the disc path ``points``: at each point the robot faces along one
    of its two segments - a lane if either is one, the one that is no transit if one is, else
    their bisector; at a repeated point (a
    corner, see ``_split_corners``) the first copy along the way in, the second along the way
    out - and base = disc - R(yaw) * offset, so each lane starts and ends with the disc on its
    line. The domain was shrunk by the offset, so every such base lies in the safety zone.
    ``fixed_yaw`` (path index -> yaw) overrides this where the heading is known (rings, U-turns);
    keyed by index, not point, so a way driven back over the same points faces the other way."""
    fixed_yaw = fixed_yaw or {}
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
        repeated = (i + 1 < n and points[i + 1] == points[i]) or (i > 0 and points[i - 1] == points[i])
        if i in fixed_yaw and not repeated:
            candidates = [(True, 1.0, (math.cos(fixed_yaw[i]), math.sin(fixed_yaw[i])))]
        elif i + 1 < n and points[i + 1] == points[i] and i > 0:
            candidates = candidates[:1]                       # corner, way in
        elif i > 0 and points[i - 1] == points[i] and i + 1 < n:
            candidates = candidates[1:]                       # corner, way out
        elif len(candidates) == 2 and (kinds[i] == "transit") != (kinds[i + 1] == "transit"):
            # a transit's end or start: face along the lap, lane or turn, so the disc is on it
            candidates = candidates[1:] if kinds[i] == "transit" else candidates[:1]
        if len(candidates) == 2 and not (candidates[0][0] or candidates[1][0]) and min(candidates[0][1], candidates[1][1]) > 0:
            # a smooth bend (an arc, a ring): face the bisector, so the base path is as smooth;
            # where a straight edge meets an arc, along the edge (else base_link's path along
            # the whole edge would be askew by the disc's swing)
            longer, shorter = max(candidates, key=lambda c: c[1]), min(candidates, key=lambda c: c[1])
            weights = (1.0, 0.0) if longer[1] >= max(STRAIGHT_EDGE, 3.0 * shorter[1]) else (1.0, 1.0)
            dx = sum(w * c[2][0] / c[1] for w, c in zip(weights, (longer, shorter)))
            dy = sum(w * c[2][1] / c[1] for w, c in zip(weights, (longer, shorter)))
            if math.hypot(dx, dy) < 1e-6:
                dx, dy = max(candidates, key=lambda c: c[:2])[2]
        else:
            dx, dy = max(candidates, key=lambda c: c[:2])[2] if candidates else (1.0, 0.0)
        yaw = math.atan2(dy, dx)
        c, s = math.cos(yaw), math.sin(yaw)
        wps.append(Waypoint(x - (c * cutter.x - s * cutter.y), y - (s * cutter.x + c * cutter.y), yaw, kinds[i]))
    return wps


def _nearest_ring_start(ring, p, straight=0.4):
    """The closed ring re-started at the point nearest ``p`` that lies on a straight edge at
    least ``straight`` long, half that from its ends (so the lap neither starts nor ends at a
    corner, where the robot would arrive facing one edge and leave along the other); a ring
    without such an edge starts at its vertex nearest ``p``."""
    pts = np.asarray(ring[:-1], dtype=float)
    a, b = pts, np.roll(pts, -1, axis=0)
    d = b - a
    lengths = np.hypot(d[:, 0], d[:, 1])
    best = None
    for i in np.flatnonzero(lengths >= straight):
        u = d[i] / lengths[i]
        t = min(max(float((np.asarray(p) - a[i]) @ u), straight / 2), lengths[i] - straight / 2)
        q = a[i] + t * u
        dist = math.hypot(q[0] - p[0], q[1] - p[1])
        if best is None or dist < best[0]:
            best = (dist, i, tuple(q))
    if best is None:
        i = int(np.argmin(np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])))
        return [tuple(q) for q in np.vstack([pts[i:], pts[:i], pts[i:i + 1]])]
    _, i, q = best
    order = np.vstack([pts[i + 1:], pts[:i + 1]])
    return [q] + [tuple(v) for v in order] + [q]


def _u_turn(a, b, heading_sign, cutter: Cutter):
    """The way in the lane frame from lane end ``a`` to the next lane's start ``b`` (disc
    centres, one spacing across), driven without stopping: base_link goes straight on to the
    farther end, a half circle of half a spacing, straight back. Planned for base_link (the disc,
    ahead of it, cannot follow a tight arc itself: its heading would not be the robot's).
    Returns [(disc point, yaw, base point)] after ``a``, ending at ``b``."""
    h_a = 0.0 if heading_sign > 0 else math.pi
    h_b = h_a + math.pi

    def base_of(p, h):
        c, s = math.cos(h), math.sin(h)
        return p[0] - (c * cutter.x - s * cutter.y), p[1] - (s * cutter.x + c * cutter.y)

    def disc_of(p, h):
        c, s = math.cos(h), math.sin(h)
        return p[0] + c * cutter.x - s * cutter.y, p[1] + s * cutter.x + c * cutter.y

    ba, bb = base_of(a, h_a), base_of(b, h_b)
    xe = max(ba[0], bb[0]) if heading_sign > 0 else min(ba[0], bb[0])
    vm, radius = 0.5 * (ba[1] + bb[1]), 0.5 * abs(bb[1] - ba[1])
    out = []
    if not math.isclose(xe, ba[0], abs_tol=1e-9):
        out.append(((xe, ba[1]), h_a))
    for phi in np.linspace(0.0, math.pi, U_TURN_SEGMENTS + 1)[1:]:
        p = (xe + heading_sign * radius * math.sin(phi), vm + (ba[1] - vm) * math.cos(phi))
        heading = math.atan2(-(ba[1] - vm) * math.sin(phi), heading_sign * radius * math.cos(phi))
        out.append((p, heading))
    out[-1] = ((xe, bb[1]), h_b)
    if not math.isclose(xe, bb[0], abs_tol=1e-9):
        out.append((bb, h_b))
    return [(disc_of(p, h), h, p) for p, h in out]


def _line_step(cells):
    """The distance between neighbouring lane lines (they are evenly spread)."""
    vs = sorted({v for cell in cells for v, _, _ in cell})
    return float(np.median(np.diff(vs))) if len(vs) > 1 else 0.0


def turn_start_base(disc, heading_sign, cutter: Cutter):
    """base_link at a lane's end in the lane frame (facing along the lane)."""
    return (disc[0] - heading_sign * cutter.x, disc[1] - heading_sign * cutter.y)


def relevant_obstacles(obstacles, region, reach):
    """The part of ``obstacles`` within ``reach`` of ``region``: farther ones cannot touch
    anything the planner checks, and buffering the speckle of a SLAM map's far walls and
    hedges costs most of the planning time."""
    if obstacles is None or obstacles.is_empty:
        return obstacles
    return union([obstacles.intersection(grow(region, reach))])


def _bridged(lines, area, angle):
    """Lane lines with the segments on each joined where the straight gap between them lies
    inside ``area`` (the inside of the last lap): a line passing just beside an island's lap
    runs on through instead of ending short of it with a turn on either side (which leaves an
    uncut wedge between the lane's end and the lap's curve)."""
    inside = prep(shrink(area, EDGE_EPS)) if not area.is_empty else None
    out = []
    for v, segs in lines:
        joined = []
        for t0, t1 in segs:
            if joined and inside is not None:
                gap = _rotate([(joined[-1][1], v), (t0, v)], angle)
                if inside.contains(LineString(gap)):
                    joined[-1] = (joined[-1][0], t1)
                    continue
            joined.append((t0, t1))
        out.append((v, joined))
    return out


MIN_ARC = 0.3       # [m] shorter arcs of an island ring (between what the safety zone cuts) are not driven
EXTRA_OPTIONS = 6   # ways to drive an island ring (or start an inner ring) weighed for its place


def _signed_area(ring):
    pts = np.asarray(ring, dtype=float)
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]))


def _ring_starts(ring, n=4):
    """A closed ring restarted at up to ``n`` places spread along it (each on a straight edge if
    it has one, see ``_nearest_ring_start``)."""
    line = LineString(ring)
    starts = []
    for k in range(n):
        q = line.interpolate(line.length * k / n).coords[0]
        restarted = _nearest_ring_start(ring, q)
        if all(restarted[0] != other[0] for other in starts):
            starts.append(restarted)
    return starts


def _insert_extras(sequence, extras, here, entries, exits, join_costs, router, transit_extra, variants=4):
    """``sequence`` ([("cell", state)], joined as ``join_costs`` says) with every item of
    ``extras`` (each a list of options: (disc points, yaws)) inserted, one at a time, where it
    adds the least: estimated transits (plus ``transit_extra`` each) into and out of it, minus
    the join it replaces. Returns [("cell", state) or ("extra", option)]."""
    options = [(i, o) for i, opts in enumerate(extras) for o in opts]
    o_in = [o[0][0] for _, o in options]
    o_out = [o[0][-1] for _, o in options]
    n_c = len(entries)
    sources = [here] + list(exits) + o_out
    targets = list(entries) + o_in
    cost = router.costs(sources, targets) + transit_extra
    cost[~np.isfinite(cost)] = DEAD_END_COST
    if join_costs is not None and n_c:
        cost[1:1 + n_c, :n_c] = join_costs
    # rows: 0 = here, 1 + s = cell state s's exit, 1 + n_c + j = option j's exit;
    # columns: s = cell state s's entry, n_c + j = option j's entry
    seq = [("cell", s, None) for _, s in sequence]

    def out_row(item):
        return 1 + item[1] if item[0] == "cell" else 1 + n_c + item[2]

    def in_col(item):
        return item[1] if item[0] == "cell" else n_c + item[2]

    left = set(range(len(extras)))
    while left:
        best = None
        for j, (i, _) in enumerate(options):
            if i not in left:
                continue
            for pos in range(len(seq) + 1):
                before = 0 if pos == 0 else out_row(seq[pos - 1])
                add = cost[before, n_c + j]
                if pos < len(seq):
                    add += cost[1 + n_c + j, in_col(seq[pos])] - cost[before, in_col(seq[pos])]
                if best is None or add < best[0]:
                    best = (add, pos, j, i)
        _, pos, j, i = best
        seq.insert(pos, ("extra", None, j))
        left.discard(i)
    # Then the whole sequence (cells and extras) improved together: an item moved elsewhere or
    # a run of items reversed, each cell's variant and each extra's option re-chosen.
    ways = {}   # item -> (cost rows it may be left by, matching columns it may be entered by)
    for c in {s // variants for kind, s, _ in seq if kind == "cell"}:
        states = list(range(c * variants, (c + 1) * variants))
        ways[("cell", c)] = ([1 + t for t in states], states)
    for i in range(len(extras)):
        js = [j for j, (owner, _) in enumerate(options) if owner == i]
        ways[("extra", i)] = ([1 + n_c + j for j in js], [n_c + j for j in js])
    items = [("cell", s // variants) if kind == "cell" else ("extra", options[j][0]) for kind, s, j in seq]
    _, picked = _improve_sequence(items, ways, cost)
    out = []
    for (kind, _), col in picked:
        out.append(("cell", col) if kind == "cell" else ("extra", options[col - n_c][1]))
    return out


def _sequence_cost(items, ways, cost):
    """The least cost of mowing ``items`` in this order from row 0 of ``cost`` (each item
    entered at one of its columns and left by the matching row, ``ways[item]`` = (rows,
    columns)) and the column chosen for each item."""
    rows, cols = ways[items[0]]
    total = cost[0, cols]
    back = []
    for item in items[1:]:
        next_rows, next_cols = ways[item]
        through = total[:, None] + cost[np.ix_(rows, next_cols)]
        back.append(np.argmin(through, axis=0))
        total = through[back[-1], np.arange(len(next_cols))]
        rows, cols = next_rows, next_cols
    k = int(np.argmin(total))
    chosen = [k]
    for arg in reversed(back):
        k = int(arg[k])
        chosen.append(k)
    chosen.reverse()
    return float(total.min()), [(item, ways[item][1][k]) for item, k in zip(items, chosen)]


def _moved(items):
    """Every order with one item moved to another place."""
    n = len(items)
    for i in range(n):
        rest = items[:i] + items[i + 1:]
        for j in range(n):
            if j != i:
                yield rest[:j] + [items[i]] + rest[j:]


def _reversed_runs(items):
    """Every order with one run of items reversed."""
    n = len(items)
    for i in range(n):
        for j in range(i + 1, n):
            yield items[:i] + items[i:j + 1][::-1] + items[j + 1:]


def _improve_sequence(items, ways, cost, max_rounds=200):
    """Local search over the order of ``items`` (see ``_sequence_cost``): move one item to
    another place or (when no move helps) reverse a run, take the first change that lowers the
    total, until none does or after ``max_rounds`` changes (None: no limit); returns the total
    and [(item, column)]."""
    items = list(items)
    best, picked = _sequence_cost(items, ways, cost)
    for _ in (itertools.count() if max_rounds is None else range(max_rounds)):
        improved = False
        for neighbours in (_moved, _reversed_runs):
            for candidate in neighbours(items):
                value, chosen = _sequence_cost(candidate, ways, cost)
                if value < best - 1e-9:
                    best, picked, items, improved = value, chosen, candidate, True
                    break
            if improved:
                break
        if not improved:
            break
    return best, picked


def order_cells(start_costs, join_costs, variants=4, exact_limit=11):
    """The order to mow the cells in: [(cell, variant)] that visits every cell once, starting
    with ``start_costs[s]`` and joining state ``s`` to ``t`` with ``join_costs[s, t]`` (state
    ``s`` = cell ``s // variants`` driven as variant ``s % variants``), the sum least.
    Held-Karp over subsets up to ``exact_limit`` cells (vectorised over states), else nearest
    next. An unreachable join (inf) costs ``DEAD_END_COST``: a cell no transit leaves is mown
    last, and if several are, as few joins as possible need the way back."""
    start_costs = np.where(np.isfinite(start_costs), start_costs, DEAD_END_COST)
    join_costs = np.where(np.isfinite(join_costs), join_costs, DEAD_END_COST)
    n_states = len(start_costs)
    n = n_states // variants
    if n == 0:
        return []
    cell_of = np.arange(n_states) // variants
    np.fill_diagonal(join_costs, np.inf)
    join_costs[cell_of[:, None] == cell_of[None, :]] = np.inf
    if n > exact_limit:
        return _local_search_order(start_costs, join_costs, variants, n)
    full = (1 << n) - 1
    best = np.full((1 << n, n_states), np.inf)
    parent = np.full((1 << n, n_states), -1, dtype=np.int64)
    for s in range(n_states):
        best[1 << cell_of[s], s] = start_costs[s]
    for mask in range(1, full + 1):
        row = best[mask]
        live = np.flatnonzero(np.isfinite(row))
        if live.size == 0 or mask == full:
            continue
        through = row[live, None] + join_costs[live]        # (live, n_states)
        arg = np.argmin(through, axis=0)
        value = through[arg, np.arange(n_states)]
        for cell in range(n):
            if mask >> cell & 1:
                continue
            states = np.arange(cell * variants, (cell + 1) * variants)
            target = mask | (1 << cell)
            better = value[states] < best[target, states]
            best[target, states[better]] = value[states[better]]
            parent[target, states[better]] = live[arg[states[better]]]
    state, mask = int(np.argmin(best[full])), full
    order = []
    while state >= 0:
        order.append((state // variants, state % variants))
        state, mask = int(parent[mask, state]), mask & ~(1 << cell_of[state])
    return order[::-1]


def _local_search_order(start_costs, join_costs, variants, n, starts=4):
    """Beyond Held-Karp's reach: nearest next from the ``starts`` cheapest first states, each
    improved by ``_improve_sequence`` (moving one cell or reversing a run of cells while that
    lowers the total, the variants re-chosen for every candidate order); the best result."""
    cell_of = np.arange(len(start_costs)) // variants
    # _sequence_cost's terms: row 0 starts, row 1 + s leaves state s; a cell is entered at its
    # variants' states and left by their rows
    cost = np.vstack([start_costs[None, :], join_costs])
    ways = {c: ([1 + s for s in range(c * variants, (c + 1) * variants)], list(range(c * variants, (c + 1) * variants)))
            for c in range(n)}
    best = None
    for first in np.argsort(start_costs)[:starts]:
        state = int(first)
        cells, seen = [int(cell_of[state])], {int(cell_of[state])}
        while len(seen) < n:
            row = np.where(np.isin(cell_of, list(seen)), np.inf, join_costs[state])
            state = int(np.argmin(row))
            cells.append(int(cell_of[state]))
            seen.add(int(cell_of[state]))
        total, picked = _improve_sequence(cells, ways, cost, max_rounds=None)
        if best is None or total < best[0]:
            best = (total, [(cell, state % variants) for cell, state in picked])
    return best[1]


def _way_back(path, p, router):
    """Out of a dead end: the way back along ``path`` (newest first) to the earlier vertex
    from which a transit to ``p`` makes the shortest total, and that transit; (None, None) if
    there is none. One search out of ``p`` estimates every vertex; the best few are routed."""
    pts = np.asarray(path[:-1], dtype=float)
    if len(pts) == 0:
        return None, None
    steps = np.hypot(*np.diff(np.asarray(path, dtype=float), axis=0).T)
    back = np.cumsum(steps[::-1])[::-1]              # path length from vertex k to the end
    total = back + router.distances_to(p, pts)
    for k in np.argsort(total)[:WAY_BACK_TRIES]:
        if not np.isfinite(total[k]):
            break
        route = router.route(path[k], p)
        if route is not None:
            return [tuple(q) for q in path[k:-1][::-1]], route
    return None, None


def _island_rings_as_laps(rings, lapped, islands, spacing):
    """Lap rings and the inside of the last lap with the domain's hole round each obstacle
    island (a tree) handed over to the island's own rings: the outermost whole island ring
    lies within the hole (the robot drives it facing along it, so it may come nearer than the
    domain's any-heading margin), and a lap along the hole's outline just beside it would cut
    the same ground again. The lanes then reach to half a spacing outside that ring, as they
    reach to half a spacing inside an outer lap. A hole shared with other obstacles or no-go
    areas keeps its lap."""
    if not islands or lapped.is_empty:
        return rings, lapped
    holes = [r for r in rings if _signed_area(r) <= 0.0]
    handed = []
    for lap in islands:
        if lap.enclosed is None:
            continue
        for hole in holes:
            hole_area = Polygon(hole)
            if (hole_area.contains(lap.enclosed) and hole_area.area < grow(lap.enclosed, spacing).area
                    and hole not in [h for h, _ in handed]):
                handed.append((hole, hole_area.difference(lap.enclosed)))
    if not handed:
        return rings, lapped
    kept = [r for r in rings if all(r is not h for h, _ in handed)]
    return kept, union([lapped] + [annulus for _, annulus in handed])


def _without_trees(rings, lapped, islands, trees, spacing):
    """(lap rings, inside of the last lap, island laps) with the trees' holes filled and their
    rings dropped (the lanes bend round them, one loops round), the other islands' holes
    handed to their rings (``_island_rings_as_laps``)."""
    if trees:
        holes = [t.hole for t in trees]
        rings = [r for r in rings if all(r is not h for h in holes)]
        lapped = union([lapped] + [Polygon(h) for h in holes])
        islands = [lap for lap in islands
                   if lap.hull is None or all(lap.hull.centroid.distance(Point(t.centre)) > 1e-6 for t in trees)]
    rings, lapped = _island_rings_as_laps(rings, lapped, islands, spacing)
    return rings, lapped, islands


def _lane_lines(ground, cutter: Cutter, spacing, params: PlannerParams):
    """(how far lane ends stay short of the last lap, lane angle, bridged lane lines)."""
    rings, lapped, _ = ground
    # Lanes lie a spacing inside the last lap and end half a spacing plus the disc's lead short
    # of it, so that base_link's U-turns between them stay inside it (the disc swings out
    # beyond, over the lap's swath).
    lane_area = union([shrink(lapped, spacing / 2)]) if rings else union([lapped])
    end_trim = cutter.offset if rings else 0.0
    angle = (choose_angle(lane_area, spacing, params.angle_step_deg, params.turn_cost_m, lapped)
             if not lane_area.is_empty else 0.0)
    return end_trim, angle, _bridged(lanes(lane_area, angle, spacing), lapped, angle)


def _bends_along(a, b, trees, bends, angle, cutter: Cutter):
    """The bends of the lane from ``a`` to ``b`` (disc points in the lane frame) round the trees
    it passes (``bends``: per tree {line offset: (circle radius, fillet radius, the hugging ring
    for the line that loops, else None)}): [(disc point, yaw, kind)] in the map frame, in driving order; each bend's first point ends a stretch of
    lane, the rest are its arc ("lap")."""
    sign = 1.0 if b[0] > a[0] else -1.0
    centres = [tuple(_rotate([t.centre], -angle)[0]) for t in trees]
    passed = sorted(((c, bend) for c, bend in zip(centres, bends)
                     if (a[0] - c[0]) * (b[0] - c[0]) < 0.0 and a[1] in bend), key=lambda t: sign * t[0][0])
    out = []
    for centre, bend in passed:
        radius, fillet, hug = bend[a[1]]
        way = bend_on_lane(centre, a[1] - sign * cutter.y, sign, radius, fillet, cutter, hug)
        for i, (disc, yaw, _) in enumerate(way):
            out.append((tuple(_rotate([disc], angle)[0]), yaw + angle, "lane" if i == 0 else "lap"))
    return out


def _tree_bends(tree, lines, angle, spacing, cutter: Cutter, footprint: Footprint, base_check, disc_free, end_trim,
                lead=1.0):
    """{line offset: (circle radius, fillet radius, hugging ring or None)} for the lane lines near
    ``tree`` (lane frame; the line nearest it loops round it on the hugging ring: its radius as a
    function of the lane frame's angle), or None if a line does not run on past the tree far enough for its bend (and its
    lanes' trimmed ends), or no circle of ``WIDENINGS`` with a fillet of ``FILLETS`` gives a bend
    that, driven either way, keeps base_link in the safety zone with the body's swept outline
    clear of every obstacle and the disc where the domain (without obstacles) lets it be; lines
    just beyond the bends are checked straight."""
    centre = tuple(_rotate([tree.centre], -angle)[0])
    nearest = min((v for v, _ in lines), key=lambda v: abs(v - centre[1]), default=None)
    if nearest is None or abs(nearest - centre[1]) >= tree.base_radius:
        return None
    chosen = {}
    for v, segs in lines:
        if abs(v - centre[1]) >= tree.base_radius + max(WIDENINGS) + footprint.half_width + spacing:
            continue
        seg = [(t0, t1) for t0, t1 in segs if t0 < centre[0] < t1]
        loop = (lambda theta: tree.hug_radius(theta + angle)) if v == nearest else None
        for radius, fillet in ((tree.base_radius + w, f) for w in WIDENINGS for f in FILLETS):
            span = reach(v - centre[1], radius, fillet) + lead
            if not seg:
                if any(t0 < centre[0] + span and centre[0] - span < t1 for t0, t1 in segs):
                    return None   # a lane ending beside the tree
                break
            t0, t1 = seg[0]
            if not (t0 + end_trim < centre[0] - span and centre[0] + span < t1 - end_trim):
                return None
            if all(_bend_clear(centre, radius, v, sign, span, fillet, loop, cutter, footprint, base_check, disc_free,
                               angle) for sign in (1.0, -1.0)):
                chosen[v] = (radius, fillet, loop)
                break
        else:
            return None
    return chosen


def _bend_clear(centre, radius, v, sign, span, fillet, loop, cutter, footprint, base_check, disc_free, angle):
    way = bend_on_lane(centre, v - sign * cutter.y, sign, radius, fillet, cutter, loop)
    ends = [(centre[0] - sign * span, v - sign * cutter.y), (centre[0] + sign * span, v - sign * cutter.y)]
    bases = [tuple(p) for p in _rotate(ends[:1] + [base for _, _, base in way] + ends[1:], angle)]
    return (all(base_check.sweep_ok(p, q, footprint) for p, q in zip(bases[:-1], bases[1:]))
            and all(disc_free.contains(Point(_rotate([disc], angle)[0])) for disc, _, _ in way))


REANGLE_STEP_DEG = 15.0   # lane directions tried for a cell of its own (besides the lawn's and across it)
# [turn costs] what a cell's own lanes must save: no U-turn joins it to its neighbours any more
# (two transits, each with two turns in place), and its lanes run on into them
REANGLE_GAIN = 6.0


def _cell_region(cell, angle, end_trim, step, lane_area):
    """The ground a cell's lanes mow (map frame): each lane's strip a line step wide, from the
    lane area's edge (the trimmed ends run on by ``end_trim``) to the other, within the lane area."""
    from shapely.affinity import rotate

    boxes = [Polygon([(t0 - end_trim, v - step / 2 - 1e-6), (t1 + end_trim, v - step / 2 - 1e-6),
                      (t1 + end_trim, v + step / 2 + 1e-6), (t0 - end_trim, v + step / 2 + 1e-6)])
             for v, t0, t1 in cell]
    local = union(boxes)
    return union([rotate(local, angle, origin=(0.0, 0.0), use_radians=True).intersection(lane_area)])


def _cell_cost(cell, turn_cost):
    """A zigzag's length plus ``turn_cost`` per lane end (as ``angle_cost`` counts a cell)."""
    return _polyline_length(_zigzag(cell, False, False)) + turn_cost * 2 * len(cell)


def _reangled_cells(cells, angle, end_trim, step, spacing, cutter_radius, lane_area, lapped, turn_cost, keep_out=None):
    """(cells, their lane angles): a cell whose ground is mown with fewer lane ends along
    another direction (a strip beside a flower bed that the lawn's lanes cross in short pieces)
    gets lanes of its own along that direction, placed over its ground and running on beyond it
    where it borders another cell, so far that their round swath ends reach the border also
    midway between two lines (the U-turn begins past the border, as it begins past the lap's
    swath at the lawn's edge), trimmed by
    ``end_trim`` as the lawn's lanes. Only where that is one zigzag cheaper by more than
    ``REANGLE_GAIN`` lane ends (``_cell_cost``), and not where its lanes would reach into ``keep_out`` (the holes of the
    trees the lanes bend round, filled for the lanes)."""
    out_cells, out_angles = [], []
    # beyond a border the lanes' round swath ends must reach the border between two lines too
    overrun = cutter_radius - math.sqrt(max(cutter_radius ** 2 - (spacing / 2) ** 2, 0.0)) + 0.02
    grow_by = end_trim + overrun
    for cell in cells:
        out_cells.append(cell)
        out_angles.append(angle)
        if len(cell) < 3:
            continue
        region = _cell_region(cell, angle, end_trim, step, lane_area)
        if region.is_empty:
            continue
        reach = union([grow(region, grow_by).intersection(lane_area)])
        if keep_out is not None and not keep_out.is_empty and reach.intersects(keep_out):
            continue
        best, best_cost = None, _cell_cost(cell, turn_cost) - REANGLE_GAIN * turn_cost
        candidates = {round((angle + math.pi / 2) % math.pi, 9)}
        candidates |= {round(math.radians(d), 9) for d in np.arange(0.0, 180.0, REANGLE_STEP_DEG)}
        for a in sorted(candidates):
            if abs(math.sin(a - angle)) < 1e-6:
                continue
            lines = _bridged(lanes(region, a, spacing, clip=reach), lapped, a)
            if any(len(segs) != 1 for _, segs in lines):
                continue
            new = decompose([(v, [(t0 + end_trim, t1 - end_trim) for t0, t1 in segs
                                  if t1 - t0 > 2 * end_trim + EDGE_EPS]) for v, segs in lines])
            if len(new) != 1 or len(new[0]) != len(lines):
                continue
            cost = _cell_cost(new[0], turn_cost)
            if cost < best_cost:
                best, best_cost = (new[0], a), cost
        if best is not None:
            out_cells[-1], out_angles[-1] = best
    return out_cells, out_angles


def planning_ground(zones_safety, zones_cut, cutter: Cutter, params: PlannerParams, obstacles=None,
                    footprint: Footprint = None):
    """What every plan over these zones starts from: (lane spacing, footprint (default:
    rosshaun_description's), the obstacles near enough to matter, the mowing domain, the transit
    router in it)."""
    spacing = cutter.diameter - params.overlap
    if spacing <= 0.0:
        raise PlanError(f"~overlap ({params.overlap} m) must be below the cutter diameter ({cutter.diameter} m)")
    if footprint is None:
        footprint = Footprint.from_dimensions(load_dimensions())
    reach = footprint.turn_radius + params.body_clearance + cutter.offset + 2 * params.transit_resolution + 0.1
    obstacles = relevant_obstacles(obstacles, union([zones_safety, zones_cut]), reach)
    domain = mow_domain(zones_safety, zones_cut, cutter, obstacles, footprint.turn_radius + params.body_clearance,
                        params.tracking_margin)
    router = _FallbackRouter(TransitRouter(domain, params.transit_resolution),
                             lambda: TransitRouter(transit_domain(zones_safety, cutter, obstacles, footprint,
                                                                  params.body_clearance),
                                                   params.transit_resolution))
    return spacing, footprint, obstacles, domain, router


def plan_mow(zones_safety, zones_cut, cutter: Cutter, params: PlannerParams = PlannerParams(),
             obstacles=None, start=None, footprint: Footprint = None, gap_passes=None):
    """The full plan from the safety zone and cut area (shapely areas), optional obstacle
    polygons (e.g. ``obstacles_from_map``), the robot's start (disc centre; default: anywhere)
    and its footprint (default: rosshaun_description's). What the plan's swaths leave uncut
    is filled (``_gap_fill``): single passes are planned again with the plan as extras
    (``gap_passes``, disc-centre segments), put where they lengthen the joins least; the rest
    is appended at the end."""
    spacing, footprint, obstacles, domain, router = planning_ground(zones_safety, zones_cut, cutter, params,
                                                                    obstacles, footprint)
    rings, lapped = perimeter_laps(domain, spacing, params.perimeter_laps, params.simplify_tolerance)
    islands, islands_skipped = island_laps(obstacles, domain, zones_safety, cutter, footprint, spacing,
                                           params.body_clearance)
    base_check = _BaseCheck(zones_safety, obstacles if obstacles is not None else Polygon(), params.body_clearance)
    # Small trees the lanes bend round (see detour.py): their hole and rings go; a tree whose
    # bends do not fit the lanes' direction is an island after all.
    trees = find_trees(obstacles, [r for r in rings if _signed_area(r) <= 0.0], zones_safety,
                       footprint.half_width + params.body_clearance,
                       footprint.turn_radius + params.body_clearance + cutter.offset + 0.05)
    disc_free = prep(mow_domain(zones_safety, zones_cut, cutter, None, 0.0, params.tracking_margin))
    while True:
        ground = _without_trees(rings, lapped, islands, trees, spacing)
        end_trim, angle, lines = _lane_lines(ground, cutter, spacing, params)
        bends = [_tree_bends(t, lines, angle, spacing, cutter, footprint, base_check, disc_free, end_trim)
                 for t in trees]
        if all(b is not None for b in bends):
            break
        trees = [t for t, b in zip(trees, bends) if b is not None]
    rings, lapped, islands = ground

    path, kinds = [], []
    fixed_yaw = {}   # path index -> the heading the robot has there (rings, U-turns)
    ways_back = []   # lengths of the ways back out of dead ends

    def append(q, kind, yaw=None):
        if yaw is not None:
            fixed_yaw[len(path)] = yaw
        path.append(tuple(q))
        kinds.append(kind)

    def go_to(p, kind_if_far):
        """Join the path to point ``p`` by a collision-free transit; out of a dead end (a strip
        reached through a passage only the laps or U-turns fit) back along the path so far."""
        if not path:
            append(p, kind_if_far)
            return True
        route = router.route(path[-1], p)
        back = []
        if route is None:
            back, route = _way_back(path, p, router)
            if route is None:
                return False
            ways_back.append(_polyline_length([path[-1]] + back))
        for q in back + route[1:]:
            append(q, kind_if_far)
        return True

    cells = decompose([(v, [(t0 + end_trim, t1 - end_trim) for t0, t1 in segs if t1 - t0 > 2 * end_trim + EDGE_EPS])
                       for v, segs in lines])
    step = _line_step(cells)
    # A cell mown with fewer lane ends along a direction of its own gets its own lanes.
    lane_area = union([shrink(lapped, spacing / 2)]) if rings else union([lapped])
    tree_holes = union([Polygon(t.hole) for t in trees]) if trees else None
    cells, cell_angles = _reangled_cells(cells, angle, end_trim, step, spacing, cutter.radius, lane_area, lapped,
                                         params.turn_cost_m, tree_holes)
    cell_steps = [step if a == angle else _line_step([c]) for c, a in zip(cells, cell_angles)]
    n_lanes = sum(len(c) for c in cells)
    skipped_laps = 0
    here = tuple(start) if start is not None else None
    # The lawn's outer edges first, nearest first; the rings inside (around no-go areas and
    # obstacles) and the islands' rings are mown between the cells, where the lanes pass by.
    outer = [r for r in rings if _signed_area(r) > 0.0]
    inner = [r for r in rings if _signed_area(r) <= 0.0]
    remaining = [("ring", r) for r in outer]
    while remaining:
        ref = here if here is not None else (remaining[0][1][0] if remaining[0][0] == "ring"
                                             else remaining[0][1].options[0][0][0])

        def options(item):
            kind, what = item
            return [(_nearest_ring_start(what, ref), {})] if kind == "ring" else what.options

        item, (pts, yaws) = min(((it, o) for it in remaining for o in options(it)),
                                key=lambda c: math.hypot(c[1][0][0][0] - ref[0], c[1][0][0][1] - ref[1]))
        remaining.remove(item)
        if not go_to(pts[0], "transit"):
            skipped_laps += 1
            continue
        if pts[0] in yaws:
            fixed_yaw[len(path) - 1] = yaws[pts[0]]
        for q in pts[1:]:
            append(q, "lap", yaws.get(q))
        here = path[-1]

    def u_turn_way(end, before_end, nxt, angle=angle, step=step):
        """The U-turn, driven without stopping, from the lane ending at ``end`` (lane frame at
        ``angle``, lines ``step`` apart; ``before_end`` its start) to the lane starting at ``nxt``
        on a neighbouring line, heading back: [(disc point, yaw)] in the map frame ending at
        ``nxt``, or None unless base_link stays in the safety zone with the outline the body
        sweeps ``body_clearance`` off every obstacle."""
        heading_sign = 1.0 if end[0] > before_end[0] else -1.0
        if abs(abs(nxt[1] - end[1]) - step) > 0.25 * step:
            return None
        turn = _u_turn(end, nxt, heading_sign, cutter)
        bases = [tuple(p) for p in _rotate([t[2] for t in turn], angle)]
        start_base = tuple(_rotate([turn_start_base(end, heading_sign, cutter)], angle)[0])
        if not all(base_check.sweep_ok(p, q, footprint) for p, q in zip([start_base] + bases[:-1], bases)):
            return None
        discs = [tuple(p) for p in _rotate([t[0] for t in turn], angle)]
        discs[-1] = tuple(_rotate([nxt], angle)[0])
        return [(d, t[1] + angle) for d, t in zip(discs, turn)]

    def u_turn(end, before_end, nxt, angle=angle, step=step):
        """Append the U-turn (see ``u_turn_way``); False if it does not fit."""
        way = u_turn_way(end, before_end, nxt, angle, step)
        if way is None:
            return False
        fixed_yaw[len(path) - 1] = (0.0 if end[0] > before_end[0] else math.pi) + angle
        for d, yaw in way:
            append(d, "turn", yaw)
        return True

    # Every cell in four variants (which line first, which end first); the order that makes the
    # joins shortest: a U-turn where the next cell starts on the neighbouring line heading back,
    # else a transit, and a cell that no transit leaves last.
    variants = [[_zigzag(cell, rev, right) for rev in (False, True) for right in (False, True)] for cell in cells]
    locals_ = [v for vs in variants for v in vs]
    entries = [tuple(_rotate([v[0]], cell_angles[s // 4])[0]) for s, v in enumerate(locals_)]
    exits = [tuple(_rotate([v[-1]], cell_angles[s // 4])[0]) for s, v in enumerate(locals_)]
    order = []
    u_turn_joins = set()   # (state, state) joined by a U-turn
    if locals_:
        here_pt = here if here is not None else entries[0]
        start_costs = router.costs([here_pt], entries)[0]
        join_costs = router.costs(exits, entries)
        # no transit: the way back along the path; it is shorter the nearer the next cell
        dead = DEAD_END_COST + np.hypot(*(np.asarray(exits)[:, None, :] - np.asarray(entries)[None, :, :]).T).T
        # a transit starts and ends with a turn in place; a U-turn is driven through
        join_costs = np.where(np.isfinite(join_costs), join_costs + 2 * params.turn_cost_m, dead)
        for s, a in enumerate(locals_):
            for t, b in enumerate(locals_):
                if (t // 4 != s // 4 and cell_angles[t // 4] == cell_angles[s // 4]
                        and (b[1][0] - b[0][0]) * (a[-2][0] - a[-1][0]) > 0.0):
                    way = u_turn_way(a[-1], a[-2], b[0], cell_angles[s // 4], cell_steps[s // 4])
                    if way is not None:
                        u_turn_joins.add((s, t))
                        join_costs[s, t] = _polyline_length([exits[s]] + [d for d, _ in way])
        order = order_cells(start_costs, join_costs)
    sequence = [("cell", 4 * ci + variant) for ci, variant in order]

    # The inner rings and the islands' rings, each put where it lengthens the joins least.
    extras = [[(ring, {}) for ring in _ring_starts(r)] for r in inner]
    extras += [lap.options[::max(1, len(lap.options) // EXTRA_OPTIONS)][:EXTRA_OPTIONS] for lap in islands]
    extras += [[([tuple(a), tuple(b)], {}), ([tuple(b), tuple(a)], {})] for a, b in gap_passes or ()]
    if extras:
        here_pt = here if here is not None else (entries[0] if entries else extras[0][0][0][0])
        sequence = _insert_extras(sequence, extras, here_pt, entries, exits, join_costs if locals_ else None,
                                  router, 2 * params.turn_cost_m)

    def lengthened(p, towards, by):
        """Lane end ``p`` (lane frame) moved ``by`` away from ``towards`` along the lane."""
        return (p[0] + math.copysign(by, p[0] - towards[0]), p[1])

    skipped_cells = []   # (cell, area its lanes would have mown) that no way reached
    last = None          # the state just mown, if it ended where planned
    for n_item, (kind, what) in enumerate(sequence):
        if kind == "extra":
            pts, yaws = what
            last = None
            if not go_to(pts[0], "transit"):
                skipped_laps += 1
                continue
            if pts[0] in yaws:
                fixed_yaw[len(path) - 1] = yaws[pts[0]]
            for q in pts[1:]:
                append(q, "lap", yaws.get(q))
            continue
        state = what
        ci, variant = divmod(state, 4)
        cell_angle, cell_step = cell_angles[ci], cell_steps[ci]
        local = list(variants[ci][variant])
        previous = locals_[last] if last is not None else None
        joined = (last, state) in u_turn_joins and u_turn(previous[-1], previous[-2], local[0], cell_angle, cell_step)
        last = None
        # Lane ends are trimmed so that U-turns fit inside the last lap; where a transit joins
        # instead, the lane runs on to its line's end (else a wedge by the lap stays uncut).
        if not joined:
            local[0] = lengthened(local[0], local[1], end_trim)
        following = sequence[n_item + 1] if n_item + 1 < len(sequence) else None
        if following is None or following[0] != "cell" or (state, following[1]) not in u_turn_joins:
            local[-1] = lengthened(local[-1], local[-2], end_trim)
        if not joined and not go_to(tuple(_rotate([local[0]], cell_angle)[0]), "transit"):
            skipped_cells.append((ci, sum(t1 - t0 for _, t0, t1 in cells[ci]) * spacing))
            continue
        pts = [tuple(p) for p in _rotate(local, cell_angle)]
        for k in range(1, len(pts)):
            if k % 2 == 1:
                if cell_angle == angle:
                    for disc, yaw, kind in _bends_along(local[k - 1], local[k], trees, bends, angle, cutter):
                        append(disc, kind, yaw)
                append(pts[k], "lane")
                continue
            if u_turn(local[k - 1], local[k - 2], local[k], cell_angle, cell_step):
                continue
            route = router.route(path[-1], pts[k])
            if route is None:
                lines = cells[ci][::-1] if variant >= 2 else cells[ci]
                skipped_cells.append((ci, sum(t1 - t0 for _, t0, t1 in lines[k // 2:]) * spacing))
                break
            for q in route[1:]:
                append(q, "turn")
        else:
            last = state

    # Where the robot cannot turn (the strip between a tree and the edge, a dead end): spurs
    # driven in and backed out along the same line, over what the plan so far leaves uncut.
    spurs = _spurs(path, domain, base_check, zones_safety, zones_cut, obstacles, cutter, footprint, params,
                   angle) if path else []
    for spur in spurs:
        if not go_to(spur.entry, "transit"):
            continue
        fixed_yaw[len(path) - 1] = spur.heading
        append(spur.end, "lane", spur.heading)
        append(spur.entry, "reverse", spur.heading)

    waypoints, path = waypoints_along(path, kinds, cutter, fixed_yaw)
    fill, patches = (_gap_fill(path, domain, zones_safety, zones_cut, cutter, params, obstacles, footprint)
                     if path else (None, []))
    singles = [patch.passes[0] for patch in patches if len(patch.passes) == 1]
    if fill is not None and gap_passes is None and singles:
        return plan_mow(zones_safety, zones_cut, cutter, params, obstacles, start, footprint, gap_passes=singles)
    if fill is not None:
        waypoints, path = waypoints + fill.waypoints, path + fill.disc_path
    return Plan(waypoints=waypoints, disc_path=path, domain=domain,
                lane_angle=angle, spacing=spacing, n_cells=len(cells), n_lanes=n_lanes,
                islands=len(islands), islands_skipped=islands_skipped, skipped_cells=skipped_cells,
                skipped_laps=skipped_laps, ways_back=ways_back,
                fill_passes=len(gap_passes or ()) + (fill.n_lanes if fill is not None else 0), trees=len(trees),
                spurs=len(spurs))


def _spurs(disc_path, domain, base_check, zones_safety, zones_cut, obstacles, cutter: Cutter, footprint: Footprint,
           params: PlannerParams, angle, resolution=0.05):
    """The spurs (``spur.plan_spurs``) over the cuttable ground that ``disc_path``'s swaths
    leave uncut, nearest first from its end."""
    from scipy import ndimage

    if params.spur_min_area <= 0.0:
        return []
    grid = _swath_grid(disc_path, zones_cut, obstacles, cutter, footprint, params, resolution)
    uncut = uncut_patches(grid.cut, grid.in_cut_area)
    if not uncut.any():
        return []
    labels, _ = ndimage.label(uncut)
    xy = grid.centres(uncut)
    disc_free = shrink(zones_cut, cutter.radius + params.tracking_margin + EDGE_EPS)
    spurs = plan_spurs(xy, resolution ** 2, domain, disc_free, zones_safety, base_check,
                       obstacles if obstacles is not None else Polygon(), footprint, cutter, params.body_clearance,
                       angle, params.spur_min_area, params.spur_max_length, labels[uncut])
    return order_spurs(spurs, disc_path[-1])


def _swath_grid(disc_path, zones_cut, obstacles, cutter: Cutter, footprint: Footprint, params: PlannerParams,
                resolution):
    """A coverage grid over the cuttable area with ``disc_path``'s swaths marked cut."""
    from .coverage import CoverageGrid

    grid = CoverageGrid(cuttable_area(zones_cut, obstacles, cutter, footprint, params.body_clearance), cutter.radius,
                        resolution)
    for a, b in zip(disc_path[:-1], disc_path[1:]):
        grid.mark_segment(a, b)
    return grid


def _gap_fill(disc_path, domain, zones_safety, zones_cut, cutter: Cutter, params: PlannerParams, obstacles, footprint,
              resolution=0.05, min_width_cells=3):
    """Passes over what the plan's own swaths leave uncut of the cuttable area, planned as the
    touch-up plans them (``touch_up.plan_touch_up``), from the plan's end, and the patches
    (``touch_up.Patch``); (None, []) if nothing is left. Where a strip of the lane area between two laps is too narrow for the lane lines to
    meet it (the lines lie a spacing apart across the whole lawn), nothing else cuts it (it was
    cut or not by the chance of a transit passing). Only gaps at least ``min_width_cells`` cells
    wide count: the cells along the outline that the disc, kept ``tracking_margin`` inside,
    just misses are no gaps."""
    from scipy import ndimage

    from .coverage import CUT, UNCUT
    from .touch_up import TouchUpParams, plan_touch_up

    grid = _swath_grid(disc_path, zones_cut, obstacles, cutter, footprint, params, resolution)
    uncut = grid.in_cut_area & ~grid.cut
    wide = ndimage.binary_opening(uncut, structure=np.ones((min_width_cells, min_width_cells), dtype=bool))
    if not wide.any():
        return None, []
    labels, _ = ndimage.label(uncut)
    gaps = np.isin(labels, np.unique(labels[wide]))
    # only where the plan goes: a lawn no transit reaches is reported as skipped, not filled
    visited = [part for part in polygons_of(domain)
               if part.distance(LineString(disc_path) if len(disc_path) > 1 else Point(disc_path[0])) < 10 * EDGE_EPS]
    gaps &= grid.cells_in(grow(union(visited), cutter.radius)) if visited else False
    if not gaps.any():
        return None, []
    coverage_map = grid.to_map()
    data = np.asarray(coverage_map.data).copy()
    data[grid.in_cut_area] = CUT
    data[gaps] = UNCUT
    coverage_map.data = data
    fill, patches = plan_touch_up(zones_safety, zones_cut, coverage_map, cutter, params, TouchUpParams(), obstacles,
                                  start=disc_path[-1], footprint=footprint)
    return (fill, patches) if fill.waypoints else (None, [])


def waypoints_along(path, kinds, cutter: Cutter, fixed_yaw=None):
    """base_link waypoints for a disc path (points, the kind of the segment into each, known
    headings by index): corners split into a stop to turn in place, crowded points dropped.
    Returns (waypoints, the disc path point of each)."""
    path, kinds, fixed_yaw = _split_corners(list(path), list(kinds), CORNER_SPLIT, fixed_yaw or {})
    return _bend_anchors(*_without_crowding(_to_waypoints(path, kinds, cutter, fixed_yaw), path), cutter)


BEND_ANCHOR = 0.05       # [m] a straight leg's point this far from a smooth bend at its end
BEND_MIN_TURN = 0.017    # [rad] (1 degree) smaller turns are no bend


def _angle_diff(a, b):
    return math.atan2(math.sin(a - b), math.cos(a - b))


def _bend_anchors(waypoints, disc_path, cutter: Cutter, anchor=BEND_ANCHOR):
    """(waypoints, disc path) with a point ``anchor`` short of each smooth bend (a turn between
    ``BEND_MIN_TURN`` and a stop's ``CORNER_SPLIT``) of a lap or ring on each of its straight
    legs (driven facing along it): where a lap's edge meets its rounded corner. A follower that
    spreads a vertex's turn over the segments either side (a path's curvature from its
    polyline, as the coverage bench's does) otherwise steers along the whole edge, a few
    millimetres off it: along the flower bed's ring in garden_default the disc's rim came
    beyond the cut area's edge and the blade went off (rows of edge cells uncut). A leg that
    ends in a smooth bend onto a corner's hop (kind turn: the hop swings the disc out of the
    cut area) keeps its points as they were: with the edge straight to its end the blade was
    still on when the swing began (bench: 3 steps outside), and with only its other end
    anchored the hop's bend alone pulled the whole edge outward."""
    n = len(waypoints)
    if n < 3:
        return waypoints, disc_path

    def heading(a, b):
        return math.atan2(b.y - a.y, b.x - a.x)

    def length(a, b):
        return math.hypot(b.x - a.x, b.y - a.y)

    def bend(k):
        """(the turn at waypoint k if it is a smooth one, else 0; whether both sides are lap)."""
        if k <= 0 or k >= n - 1:
            return 0.0, True
        a, b, c = waypoints[k - 1], waypoints[k], waypoints[k + 1]
        if length(a, b) < 1e-4 or length(b, c) < 1e-4:
            return 0.0, True
        turn = abs(_angle_diff(heading(b, c), heading(a, b)))
        return (turn if BEND_MIN_TURN < turn <= CORNER_SPLIT else 0.0), b.kind == c.kind == "lap"

    def point_on(a, h, d, kind):
        x, y = a.x + d * math.cos(h), a.y + d * math.sin(h)
        c, s = math.cos(h), math.sin(h)
        return Waypoint(x, y, h, kind), (x + c * cutter.x - s * cutter.y, y + s * cutter.x + c * cutter.y)

    out_w, out_d = [waypoints[0]], [disc_path[0]]
    for i in range(1, n):
        a, b = waypoints[i - 1], waypoints[i]
        leg = length(a, b)
        if leg > 3.0 * anchor and b.kind == "lap":
            h = heading(a, b)
            if abs(_angle_diff(a.yaw, h)) < 0.02 and abs(_angle_diff(b.yaw, h)) < 0.02:
                ends = [bend(i - 1), bend(i)]
                hop = any(turn > 0.0 and not laps for turn, laps in ends)
                for d, (turn, _) in zip((anchor, leg - anchor), ends):
                    if turn > 0.0 and not hop:
                        wp, disc = point_on(a, h, d, b.kind)
                        out_w.append(wp)
                        out_d.append(disc)
        out_w.append(b)
        out_d.append(disc_path[i])
    return out_w, out_d


def plan_shortfall(plan: Plan) -> str:
    """What the plan leaves out because no way reaches it (cells, the rest of a cell, lap rings,
    with the lane area lost), and the ways back out of dead ends, as one line; '' if nothing."""
    parts = []
    if plan.skipped_cells:
        cells = ", ".join(f"cell {ci} ({area:.1f} m^2)" for ci, area in plan.skipped_cells)
        parts.append(f"unreachable, not planned: {cells}, {plan.skipped_area:.1f} m^2 of lanes in all")
    if plan.skipped_laps:
        parts.append(f"{plan.skipped_laps} lap ring(s) unreachable, not planned")
    if plan.ways_back:
        parts.append(f"{len(plan.ways_back)} way(s) back out of dead ends, {sum(plan.ways_back):.1f} m")
    return "; ".join(parts)


def body_conflicts(waypoints, obstacles, footprint: Footprint, clearance, turn_threshold=CORNER_SPLIT):
    """Where driving ``waypoints`` would bring the robot's body nearer than ``clearance`` to
    ``obstacles``: the outline swept along each segment (facing along it; into a ``reverse``
    waypoint backwards, facing the other way), and the turn-radius
    circle at each vertex where the heading changes by more than ``turn_threshold`` (a turn in
    place). Returns [(waypoint index, "sweep" or "turn", distance)]."""
    if obstacles is None or obstacles.is_empty:
        return []
    prepared = prep(grow(obstacles, clearance - 5 * EDGE_EPS))  # buffers' chords lie inside
    conflicts = []
    heading = None
    for i in range(len(waypoints) - 1):
        a, b = waypoints[i], waypoints[i + 1]
        length = math.hypot(b.x - a.x, b.y - a.y)
        if length < 1e-6:
            continue
        reverse = b.kind == "reverse"   # backed along the segment, facing the other way
        h = math.atan2(a.y - b.y, a.x - b.x) if reverse else math.atan2(b.y - a.y, b.x - a.x)
        if heading is not None and abs(math.atan2(math.sin(h - heading), math.cos(h - heading))) > turn_threshold:
            if prepared.intersects(grow(Point(a.x, a.y), footprint.turn_radius)):
                conflicts.append((i, "turn", obstacles.distance(Point(a.x, a.y)) - footprint.turn_radius))
        heading = h
        c, s = math.cos(h), math.sin(h)
        lo, hi = (-length - footprint.rear, footprint.front) if reverse else (-footprint.rear, length + footprint.front)
        corners = [(lo, -footprint.half_width), (hi, -footprint.half_width), (hi, footprint.half_width),
                   (lo, footprint.half_width)]
        sweep = Polygon([(a.x + c * u - s * w, a.y + s * u + c * w) for u, w in corners])
        if prepared.intersects(sweep):
            conflicts.append((i, "sweep", obstacles.distance(sweep)))
    return conflicts


def swaths(disc_path, cutter: Cutter):
    """The area the blade disc sweeps along ``disc_path``."""
    if len(disc_path) < 2:
        return grow(Point(disc_path[0]), cutter.radius) if disc_path else Polygon()
    return grow(LineString(disc_path), cutter.radius)
