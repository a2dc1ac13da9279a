"""Spurs: straight lanes into ground where the robot cannot turn in place (a dead end, the strip
between a tree and the lawn's edge), driven in forward and backed out along the same line (no
ROS).

The mowing domain keeps base_link the body's turn radius plus the clearance off every obstacle,
so the robot may turn anywhere in it; the ground beyond is cut only by what passes along its
edge. A spur starts at a disc point of the domain (the robot turns there to face along it),
runs straight on while the disc stays inside the cut area and base_link in the safety zone,
and stops where the outline the body sweeps would come nearer than the clearance to an
obstacle; the robot backs out along the same line, facing the same way, so the body covers
the same strip again and nothing else.

``plan_spurs`` picks them greedily over the uncut cells of a coverage raster: on lines in
``HEADINGS`` directions (from the lane angle) and along and across the long edges of the cut
area nearby, a lateral step apart, each exit from the domain
gives one candidate, the candidate cutting most of what is still uncut is taken, until none
cuts ``min_area``.
"""
import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np
from scipy import ndimage
from shapely.geometry import LineString, Point, box
from shapely.prepared import prep

from automow_maps.geometry import contains_points, grow, rings_of

HEADINGS = 8             # directions tried, evenly spread from the lane angle (and 4 from each long edge)
ALONG_STEP = 0.025       # [m] samples along a line
LATERAL_STEP = 0.05      # [m] between candidate lines
EDGE_LENGTH = 0.5        # [m] edges of the free area this long give headings of their own
MAX_EDGES = 8            # the longest so many of them near a patch (a recorded outline has many)
OBSTACLE_SAMPLE = 0.02   # [m] the grown obstacles' outline is sampled this finely
FLUSH = 0.001           # [m] how far inside the disc's reach the flush lines put the outermost cells
MIN_LENGTH = 0.1         # [m] shorter spurs are not worth their two turns in place


@dataclass(frozen=True)
class Spur:
    entry: Tuple[float, float]   # disc centre where it starts and ends (in the mowing domain)
    end: Tuple[float, float]     # disc centre at its far end
    heading: float               # [rad] the robot faces this way both in and out
    area: float                  # [m^2] of the uncut cells it cuts (when it was chosen)

    @property
    def length(self) -> float:
        return math.hypot(self.end[0] - self.entry[0], self.end[1] - self.entry[1])


def uncut_patches(cut, cuttable, min_width_cells=3):
    """The uncut cuttable cells (a mask) of the components at least ``min_width_cells`` wide
    somewhere: the slivers along the outline that the disc, kept a tracking margin inside, just
    misses are none."""
    uncut = cuttable & ~cut
    wide = ndimage.binary_opening(uncut, structure=np.ones((min_width_cells, min_width_cells), dtype=bool))
    if not wide.any():
        return np.zeros_like(uncut)
    labels, _ = ndimage.label(uncut)
    return np.isin(labels, np.unique(labels[wide & (labels > 0)]))


def _outline_points(area, step):
    pts = []
    for geom in getattr(area, "geoms", [area]):
        for ring in [geom.exterior] + list(geom.interiors):
            line = LineString(ring.coords)
            n = max(2, int(math.ceil(line.length / step)) + 1)
            pts.extend(line.interpolate(d).coords[0] for d in np.linspace(0.0, line.length, n))
    return np.asarray(pts, float).reshape(-1, 2)


def _candidates(cells, domain, disc_free, safety, blocked, footprint, cutter, angle, max_length):
    """[(heading, entry, end, covered mask over ``cells``)] for one patch of cells (N x 2). The disc
    stays in ``disc_free``, base_link (known: the heading is) in ``safety``; each end is found to
    a millimetre (the disc's rim at the cut area's edge decides whether its last row of cells is
    cut)."""
    r = cutter.radius
    lo, hi = cells.min(axis=0), cells.max(axis=0)
    reach = max_length + footprint.front + r + 0.5
    window = box(lo[0] - reach, lo[1] - reach, hi[0] + reach, hi[1] + reach)
    domain_w, free_w, safety_w = domain.intersection(window), disc_free.intersection(window), safety.intersection(window)
    free_p, safety_p = prep(free_w), prep(safety_w)
    blocked_w = blocked.intersection(window) if blocked is not None else None
    obstacle_pts = (_outline_points(blocked_w, OBSTACLE_SAMPLE) if blocked_w is not None and not blocked_w.is_empty
                    else np.zeros((0, 2)))
    out = []
    # the lane angle's directions, and along and across the free area's long edges nearby (a
    # dead end's walls)
    headings = [angle + 2.0 * math.pi * k / HEADINGS for k in range(HEADINGS)]
    edges = sorted(((a, b) for ring in rings_of(free_w) for a, b in zip(ring[:-1], ring[1:])
                    if math.hypot(b[0] - a[0], b[1] - a[1]) >= EDGE_LENGTH),
                   key=lambda e: -math.hypot(e[1][0] - e[0][0], e[1][1] - e[0][1]))[:MAX_EDGES]
    for a, b in edges:
        edge = math.atan2(b[1] - a[1], b[0] - a[0])
        for k in range(4):
            h = edge + 0.5 * math.pi * k
            if all(abs(math.remainder(h - other, 2.0 * math.pi)) > 0.05 for other in headings):
                headings.append(h)
    for h in headings:
        c, s = math.cos(h), math.sin(h)
        cu, cw = cells @ (c, s), cells @ (-s, c)                       # the cells in the line frame
        ou, ow = obstacle_pts @ (c, s), obstacle_pts @ (-s, c)
        us = np.arange(cu.min() - max_length - r, cu.max() + r + ALONG_STEP, ALONG_STEP)
        # a grid of lines, the two that just reach the patch's outermost cells (along the cut
        # area's edge those are the row the laps' discs cut, a few millimetres inside) and those
        # along the free area's long edges parallel to the heading (a dead end's sides)
        along_edges = [float(np.dot(a, (-s, c))) + side * FLUSH for a, b in edges for side in (-1.0, 1.0)
                       if abs(math.remainder(math.atan2(b[1] - a[1], b[0] - a[0]) - h, math.pi)) < 0.01]
        offsets = np.concatenate([np.arange(cw.min() - r + LATERAL_STEP / 2, cw.max() + r, LATERAL_STEP),
                                  (cw.min() + r - FLUSH, cw.max() - r + FLUSH), along_edges])
        offsets = np.asarray([w for w in offsets if (np.abs(cw - w) < r).any()]).reshape(-1, 1)
        if not len(offsets):
            continue
        # every line's samples at once: contains_points costs a numpy pass per outline edge
        xs_all, ys_all = c * us - s * offsets, s * us + c * offsets
        bx_all, by_all = xs_all - (c * cutter.x - s * cutter.y), ys_all - (s * cutter.x + c * cutter.y)
        in_domain_all = contains_points(domain_w, xs_all, ys_all)
        in_free_all = contains_points(free_w, xs_all, ys_all) & contains_points(safety_w, bx_all, by_all)
        for k, w_disc in enumerate(offsets[:, 0]):
            xs, ys = xs_all[k], ys_all[k]
            in_domain, in_free = in_domain_all[k], in_free_all[k]
            # base_link's line: the disc sits (cutter.x, cutter.y) ahead and left of it
            w_base = w_disc - cutter.y
            strip = np.abs(ow - w_base) <= footprint.half_width + OBSTACLE_SAMPLE
            blockers = np.sort(ou[strip])
            exits = np.flatnonzero(in_domain[:-1] & ~in_domain[1:])
            for i in exits:
                base_u = us[i] - cutter.x
                ahead = blockers[blockers > base_u - footprint.rear]
                limit = (ahead[0] - footprint.front if len(ahead) else math.inf) + cutter.x
                stop = np.flatnonzero(~in_free[i + 1:])
                j_free = i + stop[0] if len(stop) else len(us) - 1
                j_limit = i + int(np.searchsorted(us[i:], min(limit, us[i] + max_length), side="right")) - 1
                j = min(j_free, j_limit)
                if us[j] - us[i] < MIN_LENGTH:
                    continue
                u_end = us[j]
                if j == j_free and j + 1 < len(us):
                    good, bad = us[j], min(us[j + 1], limit)
                    for _ in range(5):
                        mid = 0.5 * (good + bad)
                        disc = Point(c * mid - s * w_disc, s * mid + c * w_disc)
                        base = Point(disc.x - (c * cutter.x - s * cutter.y), disc.y - (s * cutter.x + c * cutter.y))
                        if free_p.contains(disc) and safety_p.contains(base):
                            good = mid
                        else:
                            bad = mid
                    u_end = good
                t = np.clip(cu, us[i], u_end)
                covered = np.hypot(cu - t, cw - w_disc) < r
                if covered.any():
                    end = (float(c * u_end - s * w_disc), float(s * u_end + c * w_disc))
                    out.append((h, (float(xs[i]), float(ys[i])), end, covered))
    return out


def plan_spurs(uncut_xy, cell_area, domain, disc_free, safety, base_check, obstacles, footprint, cutter, clearance,
               angle, min_area, max_length=3.0, patch_labels=None) -> List[Spur]:
    """Spurs over the uncut cells (centres ``uncut_xy``, N x 2, each ``cell_area``; grouped by
    ``patch_labels`` if given, else one group), each cutting at least ``min_area`` not cut
    before it: from a disc point of ``domain`` straight on at most ``max_length``, the disc in
    ``disc_free`` (the cut area shrunk by the disc's radius and a margin), base_link in
    ``safety``, the body's
    swept outline ``clearance`` off ``obstacles`` (``base_check.sweep_ok`` confirms each), and
    back. In the order chosen (most first)."""
    uncut_xy = np.asarray(uncut_xy, float).reshape(-1, 2)
    if not len(uncut_xy):
        return []
    blocked = grow(obstacles, clearance) if obstacles is not None and not obstacles.is_empty else None
    labels = np.zeros(len(uncut_xy), int) if patch_labels is None else np.asarray(patch_labels)
    spurs = []
    for label in np.unique(labels):
        cells = uncut_xy[labels == label]
        if len(cells) * cell_area < min_area:
            continue
        candidates = _candidates(cells, domain, disc_free, safety, blocked, footprint, cutter, angle, max_length)
        remaining = np.ones(len(cells), bool)
        while candidates:
            gains = [int((cov & remaining).sum()) for *_, cov in candidates]
            best = int(np.argmax(gains))
            if gains[best] * cell_area < min_area:
                break
            h, entry, end, covered = candidates.pop(best)
            base = [(p[0] - math.cos(h) * cutter.x + math.sin(h) * cutter.y,
                     p[1] - math.sin(h) * cutter.x - math.cos(h) * cutter.y) for p in (entry, end)]
            if not base_check.sweep_ok(base[0], base[1], footprint):
                continue
            spurs.append(Spur(entry, end, h, gains[best] * cell_area))
            remaining &= ~covered
    return spurs


def order_spurs(spurs, start):
    """Nearest entry next, from ``start`` (and from each spur's ``exit``: a spur without one
    ends where it began)."""
    left, out, here = list(spurs), [], start
    while left:
        nxt = min(left, key=lambda sp: math.hypot(sp.entry[0] - here[0], sp.entry[1] - here[1]))
        left.remove(nxt)
        out.append(nxt)
        here = getattr(nxt, "exit", nxt.entry)
    return out
