"""Global planner: Dijkstra on the global costmap, as navfn plans.

A step into a cell costs its length (1 or sqrt 2 cells) times ``neutral_cost + cost_factor *
cost``, so plans keep away from obstacles where there is room. Cells from INSCRIBED up are
untraversable (the robot's centre there means a collision); NO_INFORMATION cells are passable
when ``allow_unknown``. A goal in an obstacle or out of reach is replaced by the nearest
reachable cell within the tolerance (navfn's ``default_tolerance`` or GetPlan's ``tolerance``). A
start in closed cells is left by the shortest way (``Costmap.escape_depth``).

The grid path is then pulled straight wherever the straight line is no costlier than the part
of the path it replaces, so an open lawn gives one straight segment, not an 8-connected
staircase, and the local planner can follow a mowing lane exactly.
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from .costmap import INSCRIBED, LETHAL, NO_INFORMATION, Costmap
from .params import PlannerParams

_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


class PlanningError(RuntimeError):
    """No plan: the message says why (start off the map, goal unreachable, ...). ``static`` is
    true when no change of the sensed obstacles could help (the goal is off the map)."""

    def __init__(self, message, static=False):
        super().__init__(message)
        self.static = static


@dataclass(frozen=True)
class Plan:
    poses: np.ndarray          # N x 3 (x, y, yaw) in the costmap's frame, about one cell apart
    cost: float                # navfn-style path cost (sum of step costs)
    goal_moved: float          # m between the requested goal and the plan's end (tolerance used)


class GlobalPlanner:
    def __init__(self, params: PlannerParams):
        self.params = params

    def _passable(self, costmap: Costmap, start_cell):
        """Cells the robot's centre may pass, and the closed cells it may leave through (a mask, or
        None): a start in closed cells (an estimate that strayed into a keepout area, a bumper
        contact's marks) leaves them by the way out, each step no deeper in than the one before."""
        costs = costmap.costs
        passable = costs < INSCRIBED
        if self.params.allow_unknown:
            passable |= costs == NO_INFORMATION
        sc, sr = start_cell
        x, y = costmap.cell_to_world(sc, sr)
        depth = costmap.escape_depth(x, y)
        if depth > 0.0:
            reach = int(math.ceil((depth + costmap.footprint.inscribed_radius) / costmap.resolution))
            near = _disc(costmap, start_cell, reach)
            escape = near & ~passable & (costmap.closed_depth() <= depth + 0.5 * costmap.resolution) \
                & (costs != NO_INFORMATION)
            return passable, escape
        # Let the robot leave an inflated zone it is standing in too deep for that (or lethal):
        # cells within the inscribed radius of the start that are not lethal.
        r = int(math.ceil(costmap.footprint.inscribed_radius / costmap.resolution))
        passable |= _disc(costmap, start_cell, r) & (costs != LETHAL)
        return passable, None

    def _step_costs(self, costmap: Costmap):
        costs = costmap.costs.astype(float)
        costs[costmap.costs == NO_INFORMATION] = INSCRIBED - 1  # unknown: passable but dear
        return self.params.neutral_cost + self.params.cost_factor * costs

    def make_plan(self, costmap: Costmap, start: Tuple[float, float], goal: Tuple[float, float, float],
                  tolerance: Optional[float] = None) -> Plan:
        """Plan from ``start`` (x, y) to ``goal`` (x, y, yaw); raises PlanningError with the reason."""
        tolerance = self.params.default_tolerance if tolerance is None else tolerance
        h, w = costmap.height, costmap.width
        sc, sr = (int(v) for v in costmap.world_to_cell(start[0], start[1]))
        if not costmap.in_bounds(sc, sr):
            raise PlanningError(f"the robot ({start[0]:.2f}, {start[1]:.2f}) is off the global costmap", static=True)
        gc, gr = (int(v) for v in costmap.world_to_cell(goal[0], goal[1]))
        reach = tolerance + costmap.resolution * 0.5
        if not costmap.in_bounds(gc, gr) and not _box_overlaps(costmap, goal, reach):
            raise PlanningError(f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) is off the global costmap", static=True)
        if costmap.costs[sr, sc] == LETHAL:
            raise PlanningError(f"the robot ({start[0]:.2f}, {start[1]:.2f}) is in a lethal obstacle cell")

        passable, escape = self._passable(costmap, (sc, sr))
        layers = (passable, escape, costmap.closed_depth() if escape is not None else None, self._step_costs(costmap))
        goal_cell = None
        window = _search_window(costmap, (sc, sr), goal)
        if window is not None and costmap.in_bounds(gc, gr):
            # Most goals are a few metres off: search a window round start and goal first. Its
            # plan is the whole costmap's when it costs less than any path that leaves the window
            # can (one that reaches at least `margin` cells out and back at neutral_cost a cell).
            dist, trace = _dijkstra(layers, (sc, sr), window.bounds, costmap.resolution)
            if dist[gr, gc] <= 2.0 * window.margin * self.params.neutral_cost:
                goal_cell = (gc, gr)
        if goal_cell is None:
            dist, trace = _dijkstra(layers, (sc, sr), (0, h, 0, w), costmap.resolution)
            goal_cell = self._reachable_goal(costmap, dist, goal, tolerance)
        if goal_cell is None:
            blocked = costmap.in_bounds(gc, gr) and costmap.costs[gr, gc] >= INSCRIBED \
                and costmap.costs[gr, gc] != NO_INFORMATION
            why = "is in an obstacle" if blocked else "cannot be reached"
            raise PlanningError(f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) {why} and no free reachable cell is "
                                f"within the tolerance of {tolerance:.2f} m")
        rows, cols = trace(goal_cell)
        xs, ys = costmap.cell_to_world(cols, rows)
        xs[0], ys[0] = start[0], start[1]
        end_x, end_y = costmap.cell_to_world(goal_cell[0], goal_cell[1])
        goal_moved = math.hypot(end_x - goal[0], end_y - goal[1])
        if goal_moved <= costmap.resolution * 0.75:
            xs[-1], ys[-1] = goal[0], goal[1]  # the exact goal, not its cell's centre
            goal_moved = 0.0
        points = _pull_straight(costmap, np.column_stack([xs, ys]), self.params.allow_unknown)
        return Plan(_densify(points, costmap.resolution, goal[2]), float(dist[goal_cell[1], goal_cell[0]]), goal_moved)

    def _reachable_goal(self, costmap, dist, goal, tolerance):
        col, row = costmap.world_to_cell(goal[0], goal[1])
        if costmap.in_bounds(col, row) and np.isfinite(dist[row, col]):
            return int(col), int(row)
        r = int(math.ceil(tolerance / costmap.resolution))
        rows, cols = np.mgrid[max(row - r, 0):min(row + r + 1, costmap.height),
                              max(col - r, 0):min(col + r + 1, costmap.width)]
        if rows.size == 0:
            return None
        xs, ys = costmap.cell_to_world(cols, rows)
        d = np.hypot(xs - goal[0], ys - goal[1])
        ok = (d <= tolerance) & np.isfinite(dist[rows, cols])
        if not ok.any():
            return None
        # Nearest to the goal first, then the cheaper to reach.
        order = np.lexsort((dist[rows, cols][ok], np.round(d[ok], 6)))
        return int(cols[ok][order[0]]), int(rows[ok][order[0]])


@dataclass(frozen=True)
class _Window:
    bounds: Tuple[int, int, int, int]   # rows r0:r1, columns c0:c1
    margin: int                         # cells between the start's and goal's box and the window's edge


def _search_window(costmap, start_cell, goal) -> Optional[_Window]:
    """A window round start and goal (a margin of 2 m, or their distance if more), or None where
    it would hold most of the costmap anyway."""
    res = costmap.resolution
    gc, gr = (int(v) for v in costmap.world_to_cell(goal[0], goal[1]))
    sc, sr = start_cell
    margin = int(math.ceil(max(2.0, math.hypot(gc - sc, gr - sr) * res) / res))
    r0, r1 = max(min(sr, gr) - margin, 0), min(max(sr, gr) + margin + 1, costmap.height)
    c0, c1 = max(min(sc, gc) - margin, 0), min(max(sc, gc) + margin + 1, costmap.width)
    if (r1 - r0) * (c1 - c0) > 0.5 * costmap.height * costmap.width:
        return None
    return _Window((r0, r1, c0, c1), margin)


def _dijkstra(layers, start_cell, bounds, resolution):
    """Shortest path costs from the start over the cells within ``bounds`` (inf elsewhere) and
    a function giving the (rows, columns) of the cheapest path from the start to a cell."""
    r0, r1, c0, c1 = bounds
    passable, escape, depth, step = (None if a is None else a[r0:r1, c0:c1] for a in layers)
    h, w = r1 - r0, c1 - c0
    climb = 0.5 * resolution
    idx = np.arange(h * w).reshape(h, w)
    src, dst, weight = [], [], []
    for dr, dc in _NEIGHBOURS:
        here = (slice(max(-dr, 0), h - max(dr, 0)), slice(max(-dc, 0), w - max(dc, 0)))
        there = (slice(max(dr, 0), h + min(dr, 0) or None), slice(max(dc, 0), w + min(dc, 0) or None))
        ok = passable[here] & passable[there]
        if escape is not None:
            # out of closed cells only: into one from another no shallower, never from open ones
            ok |= escape[here] & (passable[there] | (escape[there] & (depth[there] <= depth[here] + climb)))
        src.append(idx[here][ok])
        dst.append(idx[there][ok])
        length = math.sqrt(2.0) if dr and dc else 1.0
        weight.append(length * step[there][ok])
    graph = csr_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))), shape=(h * w, h * w))
    first = (start_cell[1] - r0) * w + (start_cell[0] - c0)
    dist, pred = dijkstra(graph, directed=True, indices=first, return_predecessors=True)
    full = np.full(layers[0].shape, np.inf)
    full[r0:r1, c0:c1] = dist.reshape(h, w)

    def trace(cell):
        cells = [(cell[1] - r0) * w + (cell[0] - c0)]
        while cells[-1] != first:
            cells.append(pred[cells[-1]])
        rows, cols = np.divmod(np.array(cells[::-1]), w)
        return rows + r0, cols + c0

    return full, trace


def _disc(costmap, cell, radius):
    """Cells within ``radius`` cells of ``cell`` (a mask over the whole costmap)."""
    col, row = cell
    rows, cols = np.ogrid[0:costmap.height, 0:costmap.width]
    return (rows - row) ** 2 + (cols - col) ** 2 <= radius * radius


def _box_overlaps(costmap, goal, reach):
    x0, y0 = costmap.origin
    x1, y1 = x0 + costmap.width * costmap.resolution, y0 + costmap.height * costmap.resolution
    return x0 - reach <= goal[0] <= x1 + reach and y0 - reach <= goal[1] <= y1 + reach


def _line_costs(costmap, a, b):
    """Costs of every cell the segment a-b passes through (exactly: one sample between each
    pair of consecutive cell-boundary crossings)."""
    ts = [np.array([0.0, 1.0])]
    for axis, origin in ((0, costmap.origin[0]), (1, costmap.origin[1])):
        d = b[axis] - a[axis]
        if abs(d) < 1e-12:
            continue
        lo, hi = sorted((a[axis], b[axis]))
        k = np.arange(math.ceil((lo - origin) / costmap.resolution), math.floor((hi - origin) / costmap.resolution) + 1)
        ts.append((origin + k * costmap.resolution - a[axis]) / d)
    t = np.unique(np.clip(np.concatenate(ts), 0.0, 1.0))
    mid = np.concatenate([[0.0], (t[:-1] + t[1:]) / 2.0, [1.0]])
    return costmap.cost_at(a[0] + (b[0] - a[0]) * mid, a[1] + (b[1] - a[1]) * mid)


def _pull_straight(costmap, points, allow_unknown) -> np.ndarray:
    """Replace runs of the grid path by straight lines where the line's highest cost is no higher
    than the highest cost of the cells it replaces (and never untraversable)."""
    costs = costmap.cost_at(points[:, 0], points[:, 1]).astype(int)
    if allow_unknown:
        costs[costs == NO_INFORMATION] = INSCRIBED - 1
    out = [points[0]]
    anchor = 0
    j = 1
    while j < len(points):
        best = j
        k = j + 1
        while k < len(points):
            line = _line_costs(costmap, points[anchor], points[k]).astype(int)
            if allow_unknown:
                line[line == NO_INFORMATION] = INSCRIBED - 1
            if line[1:-1].max(initial=0) >= INSCRIBED or line.max() > costs[anchor:k + 1].max():
                break
            best = k
            k += 1
        out.append(points[best])
        anchor = best
        j = best + 1
    return np.array(out)


def _densify(points, spacing, goal_yaw) -> np.ndarray:
    """Poses about ``spacing`` apart along the polyline, facing along it; the last faces goal_yaw."""
    poses: List[np.ndarray] = []
    for a, b in zip(points[:-1], points[1:]):
        length = math.hypot(*(b - a))
        if length == 0.0:
            continue
        n = max(1, int(math.ceil(length / spacing)))
        t = np.arange(n)[:, None] / n
        seg = a + (b - a) * t
        yaw = np.full((n, 1), math.atan2(b[1] - a[1], b[0] - a[0]))
        poses.append(np.hstack([seg, yaw]))
    poses.append(np.array([[points[-1][0], points[-1][1], goal_yaw]]))
    return np.vstack(poses)
