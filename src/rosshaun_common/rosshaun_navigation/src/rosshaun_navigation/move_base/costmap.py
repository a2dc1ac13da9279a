"""Costmaps as costmap_2d builds them: a static layer from the map, obstacle marking and clearing
by ray tracing, a proximity layer for the SRF02 cones and the bumper, and inflation.

Costs are costmap_2d's: 0 free, 1..252 inflated, 253 inscribed (the robot's centre here means a
collision), 254 lethal, 255 no information. ``costs[row, col]`` uses the same cell layout as
:class:`rosshaun_navigation.occupancy.OccupancyMap` (row 0 at the origin's y).

A global costmap takes the map's size and resolution; a rolling window (``rolling_window``) of
``width`` x ``height`` metres follows the robot, keeping what its obstacle layers have seen as it
moves. Obstacles clear when a ray or an SRF02 cone passes through free space again.

A keepout mask (Nav2's keepout filter, here from field_publisher's ``field/keepout``) closes its
cells to the robot's centre: they cost at least INSCRIBED whatever the other layers say, unknown
included, and are never cleared. They are no obstacle: the footprint may overlap them, so the
robot passes along a no-go area's edge. A robot whose centre stands in closed cells (its estimate
strayed into a keepout area, or a bumper contact marked the cells round it) may leave them: the
planners let it cross closed cells that lie no deeper in the closed region than it stands
(``closed_depth``, up to ``escape_distance``), so it takes the shortest way out and cannot cut
across a no-go area on the way.
"""
import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np
from scipy import ndimage

from ..occupancy import OccupancyMap
from .params import CostmapParams

FREE_SPACE = 0
INSCRIBED = 253
LETHAL = 254
NO_INFORMATION = 255


@dataclass(frozen=True)
class Footprint:
    """The robot outline in base_link (padded) and the radii the costmap and planners use."""

    polygon: Tuple[Tuple[float, float], ...]
    inscribed_radius: float
    circumscribed_radius: float

    @classmethod
    def from_polygon(cls, polygon: Sequence[Tuple[float, float]], padding=0.0):
        pts = np.asarray(polygon, dtype=float)
        if pts.ndim != 2 or pts.shape[0] < 3 or pts.shape[1] != 2:
            raise ValueError(f"footprint: expected at least three [x, y] points, got {polygon!r}")
        if padding:
            # Push each vertex away from the centroid (as costmap_2d's padFootprint does per axis).
            pts = pts + np.sign(pts - pts.mean(axis=0)) * padding
        edges = np.roll(pts, -1, axis=0) - pts
        # Distance from base_link (0, 0) to each edge segment.
        t = np.clip(-(pts * edges).sum(axis=1) / (edges * edges).sum(axis=1), 0.0, 1.0)
        closest = pts + t[:, None] * edges
        inscribed = float(np.hypot(closest[:, 0], closest[:, 1]).min())
        circumscribed = float(np.hypot(pts[:, 0], pts[:, 1]).max())
        return cls(tuple(map(tuple, pts.tolist())), inscribed, circumscribed)

    @classmethod
    def circle(cls, radius: float):
        angles = np.linspace(0.0, 2.0 * math.pi, 16, endpoint=False)
        polygon = tuple(zip((radius * np.cos(angles)).tolist(), (radius * np.sin(angles)).tolist()))
        return cls(polygon, radius * math.cos(math.pi / 16), radius)

    def sample_points(self, spacing: float, interior=False) -> np.ndarray:
        """Points on the outline every ``spacing`` (and, with ``interior``, on a grid twice as
        coarse inside it): what a collision check looks up."""
        pts = np.asarray(self.polygon)
        outline = []
        for a, b in zip(pts, np.roll(pts, -1, axis=0)):
            n = max(1, int(math.ceil(np.hypot(*(b - a)) / spacing)))
            outline.append(a + (b - a) * np.arange(n)[:, None] / n)
        outline = np.vstack(outline)
        if not interior:
            return outline
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        gx, gy = np.meshgrid(np.arange(lo[0], hi[0], 2 * spacing), np.arange(lo[1], hi[1], 2 * spacing))
        grid = np.column_stack([gx.ravel(), gy.ravel()])
        inside = _points_in_polygon(grid, pts)
        return np.vstack([outline, grid[inside]])


def _points_in_polygon(points, polygon):
    x, y = points[:, 0], points[:, 1]
    inside = np.zeros(len(points), dtype=bool)
    for (x1, y1), (x2, y2) in zip(polygon, np.roll(polygon, -1, axis=0)):
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < xint)
    return inside


def inflation_cost(distance, inscribed_radius, cost_scaling_factor):
    """costmap_2d's inflation cost for a cell ``distance`` metres from the nearest obstacle cell:
    254 on it, 253 within the inscribed radius, then 252 * exp(-factor * (d - inscribed))."""
    d = np.asarray(distance, dtype=float)
    cost = np.floor((INSCRIBED - 1) * np.exp(-cost_scaling_factor * (d - inscribed_radius)))
    cost = np.where(d <= inscribed_radius, INSCRIBED, cost)
    cost = np.where(d == 0.0, LETHAL, cost)
    return cost.astype(np.uint8) if cost.ndim else int(cost)


def inflate(costs: np.ndarray, resolution, inscribed_radius, inflation_radius, cost_scaling_factor,
            distance=None):
    """Inflate the lethal cells of ``costs`` (uint8). Cells keep the higher of their own and the
    inflated cost; unknown cells are overwritten only from INSCRIBED up, as costmap_2d does.
    ``distance``: the cells' distance to the nearest lethal cell, if already computed."""
    lethal = costs == LETHAL
    out = costs.copy()
    if not lethal.any():
        return out
    if distance is None:
        distance = ndimage.distance_transform_edt(~lethal, sampling=resolution)
    near = distance <= inflation_radius + 1e-9
    inflated = np.zeros_like(costs)
    inflated[near] = inflation_cost(distance[near], inscribed_radius, cost_scaling_factor)
    unknown = costs == NO_INFORMATION
    out = np.where(unknown, np.where(inflated >= INSCRIBED, inflated, out), np.maximum(out, inflated))
    return out.astype(np.uint8)


class EchoFilter:
    """Passes an ultrasonic echo on only when the same sensor's last ``confirmations`` echoes
    agree within ``window`` metres: random echoes off droplets or grass then mark nothing, while a
    real obstacle answers every ping. Readings without an echo pass through (they only clear)."""

    def __init__(self, confirmations=2, window=0.1):
        self.confirmations = confirmations
        self.window = window
        self._recent = {}

    def filter(self, sensor, distance, max_range):
        """The distance to use for ``sensor``'s reading: itself, or +inf (no echo) if unconfirmed."""
        echo = math.isfinite(distance) and distance < max_range or distance == -math.inf
        if not echo:
            self._recent[sensor] = []
            return distance
        recent = (self._recent.get(sensor, []) + [distance])[-self.confirmations:]
        self._recent[sensor] = recent
        finite = [max(d, 0.0) for d in recent]
        if len(recent) >= self.confirmations and max(finite) - min(finite) <= self.window:
            return distance
        return math.inf


class Costmap:
    """One costmap (global or rolling window). Not thread safe: the node holds a lock."""

    def __init__(self, params: CostmapParams, footprint: Footprint, static_map: Optional[OccupancyMap] = None):
        self.params = params
        self.footprint = footprint
        self._map = None
        self._keepout_mask = None
        if params.rolling_window:
            self.resolution = params.resolution
            self.width = int(round(params.width / self.resolution))
            self.height = int(round(params.height / self.resolution))
            self.origin = (-params.width / 2.0, -params.height / 2.0)
            self._allocate()
            if static_map is not None and params.static_map:
                self._map = static_map
                self._fill_static_window()
        else:
            if static_map is None:
                raise ValueError("a costmap that is not a rolling window needs the map")
            self.set_static_map(static_map)
        self._footprint_points = footprint.sample_points(self.resolution * 0.7, interior=True)
        self.update()

    # --- geometry --------------------------------------------------------------------------------
    def _allocate(self):
        shape = (self.height, self.width)
        self.static = np.full(shape, NO_INFORMATION if self.params.track_unknown_space else FREE_SPACE, np.uint8)
        self.obstacles = np.zeros(shape, np.uint8)
        self.proximity = np.zeros(shape, np.uint8)
        self.seen = np.zeros(shape, bool)
        self.hit_once = np.zeros(shape, bool)   # far scan hits waiting for a second scan to confirm them
        self.marked_at = np.full(shape, np.inf)  # when a sensor last marked the cell (inf: never decays)
        self.keepout = self._sample_keepout()
        self.costs = self.static.copy()
        self._closed_depth = None

    def set_static_map(self, grid: OccupancyMap):
        """(Re)load the static layer; a global costmap takes the map's geometry (layers reset)."""
        if grid.origin[2] != 0.0:
            raise ValueError("costmap: maps with a rotated origin are not supported")
        self._map = grid
        if self.params.rolling_window:
            self._fill_static_window()
            return
        self.resolution = grid.resolution
        self.width, self.height = grid.width, grid.height
        self.origin = (grid.origin[0], grid.origin[1])
        self._allocate()
        if self.params.static_map:
            self.static = self._static_costs(grid.data)

    def set_keepout(self, mask: Optional[OccupancyMap]):
        """Use ``mask`` (cells >= ``keepout_threshold`` kept out; cells off the mask and unknown
        ones are not) from the next ``update()``; None removes it."""
        self._keepout_mask = mask
        self.keepout = self._sample_keepout()

    def _sample_keepout(self):
        if self._keepout_mask is None:
            return np.zeros((self.height, self.width), bool)
        return self._sample(self._keepout_mask) >= self.params.keepout_threshold

    def _sample(self, grid: OccupancyMap):
        """``grid``'s value at each of this costmap's cell centres; -1 (unknown) off the grid."""
        rows, cols = np.mgrid[0:self.height, 0:self.width]
        xs, ys = self.cell_to_world(cols, rows)
        mc, mr = grid.world_to_cell(xs, ys)
        inside = grid.in_bounds(mc, mr)
        values = np.full(xs.shape, -1, np.int16)
        values[inside] = grid.data[mr[inside], mc[inside]]
        return values

    def _static_costs(self, occupancy):
        unknown_value = NO_INFORMATION if self.params.track_unknown_space else FREE_SPACE
        costs = np.where(occupancy < 0, unknown_value, FREE_SPACE).astype(np.uint8)
        costs[occupancy >= self.params.lethal_cost_threshold] = LETHAL
        return costs

    def _fill_static_window(self):
        self.static = self._static_costs(self._sample(self._map))

    def world_to_cell(self, x, y):
        col = np.floor((np.asarray(x, float) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y, float) - self.origin[1]) / self.resolution).astype(int)
        return col, row

    def cell_to_world(self, col, row):
        return (self.origin[0] + (np.asarray(col) + 0.5) * self.resolution,
                self.origin[1] + (np.asarray(row) + 0.5) * self.resolution)

    def in_bounds(self, col, row):
        return (col >= 0) & (col < self.width) & (row >= 0) & (row < self.height)

    def update_origin(self, robot_x, robot_y):
        """Rolling window: centre on the robot (snapped to whole cells), keeping what overlaps."""
        if not self.params.rolling_window:
            return
        res = self.resolution
        new_origin = (math.floor(robot_x / res + 1e-9) * res - self.width // 2 * res,
                      math.floor(robot_y / res + 1e-9) * res - self.height // 2 * res)
        dc = int(round((new_origin[0] - self.origin[0]) / res))
        dr = int(round((new_origin[1] - self.origin[1]) / res))
        if dc == 0 and dr == 0:
            return
        for name, fill in (("obstacles", 0), ("proximity", 0), ("seen", False), ("hit_once", False),
                           ("marked_at", np.inf)):
            setattr(self, name, _shift(getattr(self, name), dr, dc, fill))
        self.origin = new_origin
        self.keepout = self._sample_keepout()
        if self._map is not None:
            self._fill_static_window()
        else:
            self.static = np.full_like(self.static, NO_INFORMATION if self.params.track_unknown_space else FREE_SPACE)

    # --- sensors ---------------------------------------------------------------------------------
    def _ray_cells(self, ox, oy, angles, lengths):
        """Cells along rays from (ox, oy) up to (not including) ``lengths``; flat (rows, cols)."""
        step = self.resolution / 2.0
        n = int(math.ceil(float(np.max(lengths, initial=0.0)) / step))
        if n == 0:
            return np.empty(0, int), np.empty(0, int)
        t = np.arange(n) * step
        keep = t[None, :] < (lengths[:, None] - step)
        xs = ox + np.cos(angles)[:, None] * t[None, :]
        ys = oy + np.sin(angles)[:, None] * t[None, :]
        col, row = self.world_to_cell(xs[keep], ys[keep])
        inside = self.in_bounds(col, row)
        return row[inside], col[inside]

    def mark_and_clear_scan(self, ox, oy, angles, ranges, range_min, range_max, stamp=None):
        """Ray-trace a scan taken at (ox, oy): clear along each ray, then mark the hits.
        ``angles`` are the rays' directions in this costmap's frame; rays with no return (inf or
        >= range_max) clear out to raytrace_range. Unless mark_single_ray_hits, a hit marks only
        where a neighbouring ray ends close by: a real surface answers several adjacent rays,
        while an ultrasonic ground or droplet echo merged into one ray of the 3sd scan does not
        (it still clears up to its range). Hits beyond confirm_range need a second scan. ``stamp``
        [s] dates the marks for mark_decay_time (None: they never decay)."""
        angles = np.asarray(angles, float)
        ranges = np.asarray(ranges, float)
        valid = np.isfinite(ranges) & (ranges >= range_min) & (ranges < range_max)
        no_return = (np.isposinf(ranges) | (ranges >= range_max)) & ~np.isnan(ranges)
        clear_len = np.where(valid, np.minimum(ranges, self.params.raytrace_range), 0.0)
        clear_len = np.where(no_return, min(self.params.raytrace_range, range_max), clear_len)
        hit = valid & (ranges <= self.params.obstacle_range)
        # Hits of earlier scans, before this one's rays clear them: a wall seen at a glancing
        # angle has this scan's rays pass through cells the last scan hit.
        earlier = ndimage.binary_dilation(self.hit_once, np.ones((3, 3), bool)) \
            if (hit & (ranges > self.params.confirm_range)).any() else None
        rows, cols = self._ray_cells(ox, oy, angles, clear_len)
        self.obstacles[rows, cols] = FREE_SPACE
        self.seen[rows, cols] = True
        self.hit_once[rows, cols] = False
        if not self.params.mark_single_ray_hits and len(ranges) > 2:
            hit &= _agrees_with_a_neighbour(ranges, self.resolution)
        hx = ox + np.cos(angles[hit]) * ranges[hit]
        hy = oy + np.sin(angles[hit]) * ranges[hit]
        col, row = self.world_to_cell(hx, hy)
        inside = self.in_bounds(col, row)
        col, row, far = col[inside], row[inside], ranges[hit][inside] > self.params.confirm_range
        if far.any():
            # Beyond confirm_range a hit marks only where an earlier scan hit the same spot
            # (within a cell) and no ray has cleared it since: a wall answers every sweep, the
            # scanner's ultrasonic grass echoes (and the chords interpolated between them) do not.
            confirmed = earlier[row, col]
            self.hit_once[row[far], col[far]] = True
            keep = ~far | confirmed
            col, row = col[keep], row[keep]
        self.obstacles[row, col] = LETHAL
        self.seen[row, col] = True
        if stamp is not None:
            self.marked_at[row, col] = stamp

    def mark_and_clear_range(self, ox, oy, yaw, field_of_view, distance, min_range, max_range, mark=True,
                             stamp=None):
        """An SRF02 cone from (ox, oy) looking along ``yaw``: clear the proximity layer inside the
        cone up to the echo (or range_clear_range), and mark the arc at an echo within
        range_obstacle_range, unless a known obstacle in the cone explains the echo. ``mark`` False
        (an echo not yet confirmed) only clears, up to the echo. +inf or >= max_range means no echo; -inf (too close) marks at min_range.
        ``stamp`` [s] dates the marks for mark_decay_time (None: they never decay)."""
        if math.isnan(distance):
            return
        if distance == -math.inf:
            distance = min_range
        echo = min_range <= distance < max_range
        clear_to = min(distance if echo else max_range, self.params.range_clear_range)
        spread = np.linspace(-field_of_view / 2.0, field_of_view / 2.0,
                             max(3, int(math.ceil(field_of_view * max(clear_to, distance if echo else 0.0)
                                                  / (self.resolution / 2.0))) + 1))
        angles = yaw + spread
        rows, cols = self._ray_cells(ox, oy, angles, np.full(len(angles), clear_to))
        self.proximity[rows, cols] = FREE_SPACE
        if mark and echo and distance <= self.params.range_obstacle_range:
            col, row = self.world_to_cell(ox + np.cos(angles) * distance, oy + np.sin(angles) * distance)
            inside = self.in_bounds(col, row)
            if self._echo_explained(ox, oy, angles, distance):
                return
            self.proximity[row[inside], col[inside]] = LETHAL
            if stamp is not None:
                self.marked_at[row[inside], col[inside]] = stamp

    def _echo_explained(self, ox, oy, angles, distance):
        """Whether a lethal cell of the static or the scan layer lies in the cone within
        range_explained_window of the echo: then that obstacle (a fence seen obliquely) answered,
        and marking the cone's whole arc would put a wall of false obstacles into free space."""
        window = self.params.range_explained_window
        if window <= 0:
            return False
        radii = np.arange(max(distance - window, 0.0), distance + window + 1e-9, self.resolution / 2.0)
        xs = ox + np.cos(angles)[:, None] * radii[None, :]
        ys = oy + np.sin(angles)[:, None] * radii[None, :]
        col, row = self.world_to_cell(xs.ravel(), ys.ravel())
        inside = self.in_bounds(col, row)
        row, col = row[inside], col[inside]
        return bool(((self.static[row, col] == LETHAL) | (self.obstacles[row, col] == LETHAL)).any())

    def mark_points(self, xs, ys):
        """Mark world points as lethal in the proximity layer (the bumper bar on contact); these
        marks never decay, even where a sensor's mark of the same cell would have."""
        col, row = self.world_to_cell(xs, ys)
        inside = self.in_bounds(col, row)
        self.proximity[row[inside], col[inside]] = LETHAL
        self.marked_at[row[inside], col[inside]] = np.inf

    def clear_obstacles(self, around: Optional[Tuple[float, float]] = None, keep_within: float = 0.0):
        """Reset the obstacle and proximity layers; with ``around``, only cells farther than
        ``keep_within`` from that point (move_base's conservative reset)."""
        if around is None:
            mask = np.ones(self.obstacles.shape, bool)
        else:
            rows, cols = np.mgrid[0:self.height, 0:self.width]
            xs, ys = self.cell_to_world(cols, rows)
            mask = np.hypot(xs - around[0], ys - around[1]) > keep_within
        self.obstacles[mask] = FREE_SPACE
        self.proximity[mask] = FREE_SPACE
        self.seen[mask] = False
        self.hit_once[mask] = False
        self.marked_at[mask] = np.inf

    def clear_footprint(self, pose):
        """Clear the sensed layers under the footprint at ``pose`` (costmap_2d's
        footprint_clearing_enabled): the robot stands there, so nothing else can; a mark there
        (an ultrasonic echo off the robot's own turret, say) would block every move."""
        x, y, yaw = pose
        reach = self.footprint.circumscribed_radius
        c0, r0 = self.world_to_cell(x - reach, y - reach)
        c1, r1 = self.world_to_cell(x + reach, y + reach)
        rows, cols = np.mgrid[max(r0, 0):min(r1 + 1, self.height), max(c0, 0):min(c1 + 1, self.width)]
        if not rows.size:
            return
        xs, ys = self.cell_to_world(cols.ravel(), rows.ravel())
        c, s = math.cos(yaw), math.sin(yaw)
        local = np.column_stack([c * (xs - x) + s * (ys - y), -s * (xs - x) + c * (ys - y)])
        under = _points_in_polygon(local, np.asarray(self.footprint.polygon))
        row, col = rows.ravel()[under], cols.ravel()[under]
        self.obstacles[row, col] = FREE_SPACE
        self.proximity[row, col] = FREE_SPACE
        self.hit_once[row, col] = False

    # --- costs -----------------------------------------------------------------------------------
    def expire_marks(self, now):
        """Drop the scan and SRF02 marks no sensor has marked again for mark_decay_time before
        ``now`` [s]. A false echo marked just before the robot drives past it ends up beside or
        behind the robot, where neither the turret's sweep (+/-110 deg) nor the SRF02 cones look
        again, and no ray ever clears it: it then blocks every turn in place (demo session 9: one
        stall in three in open lawn had such a mark 0.3-0.4 m beside the chassis). Real obstacles
        in view are marked again by every sweep and ping."""
        decay = self.params.mark_decay_time
        if decay <= 0:
            return
        old = self.marked_at < now - decay
        if old.any():
            self.obstacles[old] = FREE_SPACE
            self.proximity[old] = FREE_SPACE
            self.marked_at[old] = np.inf

    def update(self, robot_pose=None, now=None):
        """Combine the layers (maximum) and inflate: refresh ``costs``. With ``robot_pose`` (x, y,
        yaw in this costmap's frame) and footprint_clearing_enabled, the footprint is cleared first;
        with ``now`` [s], marks older than mark_decay_time are dropped first."""
        if now is not None:
            self.expire_marks(now)
        if robot_pose is not None and self.params.footprint_clearing_enabled:
            self.clear_footprint(robot_pose)
        combined = self.static.copy()
        if self.params.track_unknown_space:
            combined[(combined == NO_INFORMATION) & self.seen] = FREE_SPACE
        layered = np.maximum(self.obstacles, self.proximity)
        combined = np.where(combined == NO_INFORMATION, np.where(layered == LETHAL, LETHAL, combined),
                            np.maximum(combined, layered)).astype(np.uint8)
        p = self.params
        lethal = combined == LETHAL
        if lethal.any():
            self.distance = ndimage.distance_transform_edt(~lethal, sampling=self.resolution)
        else:
            self.distance = np.full(combined.shape, np.inf)
        costs = inflate(combined, self.resolution, self.footprint.inscribed_radius, p.inflation_radius,
                        p.cost_scaling_factor, self.distance)
        closed = self.keepout & ((costs < INSCRIBED) | (costs == NO_INFORMATION))
        costs[closed] = INSCRIBED
        self.costs = costs
        self._closed_depth = None
        return self.costs

    def closed_depth(self) -> np.ndarray:
        """Per cell, how deep (m) it lies in the region closed to the robot's centre: 0 where the
        centre may go (cost below INSCRIBED, or unknown), the distance to the nearest such cell
        in INSCRIBED cells, inf in lethal ones (no way leads through an obstacle)."""
        if self._closed_depth is None:
            closed = (self.costs >= INSCRIBED) & (self.costs != NO_INFORMATION)
            if closed.all():
                depth = np.full(closed.shape, np.inf)
            else:
                depth = ndimage.distance_transform_edt(closed, sampling=self.resolution)
            depth[self.costs == LETHAL] = np.inf
            self._closed_depth = depth
        return self._closed_depth

    def depth_at(self, xs, ys):
        """``closed_depth`` at world points; 0 off the costmap (read as unknown there)."""
        col, row = self.world_to_cell(xs, ys)
        inside = self.in_bounds(col, row)
        out = np.zeros(np.shape(col))
        out[inside] = self.closed_depth()[row[inside], col[inside]]
        return out

    def escape_depth(self, x, y) -> float:
        """How deep in closed cells the point (x, y) stands if the robot may leave them from
        there (0 < depth <= escape_distance); 0 otherwise (free, lethal, or too deep)."""
        cost = int(self.cost_at(x, y)[()])
        if cost < INSCRIBED or cost >= LETHAL:
            return 0.0          # (without the distance transform: the robot is almost always out)
        depth = float(self.depth_at(x, y)[()])
        return depth if 0.0 < depth <= self.params.escape_distance else 0.0

    def blocked_on_the_way_out(self, xs, ys, escape_depth: float) -> np.ndarray:
        """Which points of paths (the last axis runs along each path, from the robot) its centre
        may not pass: closed cells, except, when it stands ``escape_depth`` > 0 deep in them, those
        on its way out: each no deeper than the shallowest before it (half a cell of slack), so a
        path only climbs out, and once out it may not enter closed cells again."""
        costs = self.cost_at(xs, ys)
        blocked = (costs >= INSCRIBED) & (costs != NO_INFORMATION)
        if escape_depth > 0.0:
            depth = np.where(blocked, self.depth_at(xs, ys), 0.0)
            start = np.full(depth.shape[:-1] + (1,), escape_depth)
            shallowest = np.minimum.accumulate(np.concatenate([start, depth], axis=-1), axis=-1)[..., :-1]
            blocked &= depth > shallowest + 0.5 * self.resolution
        return blocked

    def static_only(self) -> "Costmap":
        """A copy holding only the static layer (what no obstacle clearing can change)."""
        clone = object.__new__(Costmap)
        clone.__dict__.update(self.__dict__)
        clone.obstacles = np.zeros_like(self.obstacles)
        clone.proximity = np.zeros_like(self.proximity)
        clone.seen = np.zeros_like(self.seen)
        clone.hit_once = np.zeros_like(self.hit_once)
        clone.marked_at = np.full_like(self.marked_at, np.inf)
        clone.update()
        return clone

    def cost_at(self, xs, ys):
        """Costs at world points; points outside the costmap read NO_INFORMATION."""
        col, row = self.world_to_cell(xs, ys)
        inside = self.in_bounds(col, row)
        out = np.full(np.shape(col), NO_INFORMATION, np.uint8)
        out[inside] = self.costs[row[inside], col[inside]]
        return out

    def footprint_collides(self, poses) -> np.ndarray:
        """Whether the footprint at each pose (N x 3: x, y, yaw) covers a lethal cell."""
        poses = np.asarray(poses, float).reshape(-1, 3)
        # Only poses within the circumscribed radius of a lethal cell need the full check.
        col, row = self.world_to_cell(poses[:, 0], poses[:, 1])
        inside = self.in_bounds(col, row)
        clearance = np.zeros(len(poses))
        clearance[inside] = self.distance[row[inside], col[inside]]
        near = clearance <= self.footprint.circumscribed_radius + self.resolution
        result = np.zeros(len(poses), bool)
        if near.any():
            result[near] = self._footprint_hits(poses[near])
        return result

    def reversing_collides(self, pose, distance: float) -> bool:
        """Whether backing straight up ``distance`` metres from ``pose`` (x, y, yaw) sweeps the
        footprint over a lethal cell. Only the strip behind the footprint's rear counts: what the
        footprint covers now (the tree the bumper is pressed against, its inflation) is what the
        robot backs away from, not something in its way."""
        pts = np.asarray(self.footprint.polygon)
        rear = pts[:, 0].min()
        lo, hi = pts[:, 1].min(), pts[:, 1].max()
        step = self.resolution * 0.7
        gx, gy = np.meshgrid(np.arange(rear - distance, rear, step), np.append(np.arange(lo, hi, step), hi))
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        xs, ys = x + c * gx.ravel() - s * gy.ravel(), y + s * gx.ravel() + c * gy.ravel()
        return bool((self.cost_at(xs, ys) == LETHAL).any())

    def _footprint_hits(self, poses):
        pts = self._footprint_points
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        xs = poses[:, 0:1] + c * pts[None, :, 0] - s * pts[None, :, 1]
        ys = poses[:, 1:2] + s * pts[None, :, 0] + c * pts[None, :, 1]
        return (self.cost_at(xs, ys) == LETHAL).any(axis=1)

    def to_occupancy_map(self, frame_id="map") -> OccupancyMap:
        """The costs as an OccupancyGrid's values, translated as costmap_2d publishes them."""
        costs = self.costs.astype(np.int16)
        data = np.rint(costs * 98.0 / 252.0 + 1.0).astype(np.int16)
        data[costs == FREE_SPACE] = 0
        data[costs == INSCRIBED] = 99
        data[costs == LETHAL] = 100
        data[costs == NO_INFORMATION] = -1
        return OccupancyMap(data.astype(np.int8), self.resolution, (self.origin[0], self.origin[1], 0.0), frame_id)


def _agrees_with_a_neighbour(ranges, resolution):
    """Rays whose range is within max(resolution, 5 %) of the previous or the next ray's."""
    tolerance = np.maximum(resolution, 0.05 * np.where(np.isfinite(ranges), ranges, 0.0))
    with np.errstate(invalid="ignore"):
        diff = np.abs(np.diff(ranges))
    close = np.zeros(len(ranges) + 1, bool)
    close[1:-1] = diff <= np.minimum(tolerance[:-1], tolerance[1:]) + 1e-9
    return close[:-1] | close[1:]


def _shift(array, dr, dc, fill):
    """Contents of ``array`` seen from an origin moved by (dr, dc) cells."""
    out = np.full_like(array, fill)
    h, w = array.shape
    if abs(dr) >= h or abs(dc) >= w:
        return out
    src_r = slice(max(dr, 0), h + min(dr, 0))
    dst_r = slice(max(-dr, 0), h + min(-dr, 0))
    src_c = slice(max(dc, 0), w + min(dc, 0))
    dst_c = slice(max(-dc, 0), w + min(-dc, 0))
    out[dst_r, dst_c] = array[src_r, src_c]
    return out
