"""Lanes that bend round a small tree instead of ending at it (no ROS).

A trunk in the middle of the lawn used to split every lane line near it into two cells, with
two rings round it (the hugging ring and one a spacing out) and transits and turns in place
between the pieces: about 85-95 s of a 1830 s mow per tree in ``garden_default``. Here the
lines run on through the tree's hole in the mowing domain, and each lane that would come too
near the trunk leaves its line on a fillet arc, follows a circle round the trunk on its own
side and comes back on a mirrored fillet; the hugging ring itself stays (the ground next to
the trunk). The circle lies a little (``WIDENINGS``) beyond the hugging ring, their swaths
overlapping, because the bumper leads the axle: a lane heading at the trunk on the hugging
ring's circle would swing its front corner into it.

Everything is planned for base_link (the disc, ahead of it, cannot follow a tight arc
itself), in a frame where the lane runs along +x and the trunk's centre is the origin, then
placed on the lane. The circle and the fillets are wide enough for the robot to drive them at
full speed within move_base's yaw rate.
"""
import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon

from automow_maps.geometry import grow, polygons_of

FILLETS = (0.4, 0.6, 0.9, 1.3, 2.0, 3.0)   # [m] base_link's arcs off and back onto the lane line, tightest
                                          # first (0.4 m: 0.3 m/s at 0.75 rad/s); the first whose bend
                                          # keeps the body clear is taken (the bumper leads the axle)
ARC_STEP = 0.05       # [m] between the points of the arcs
TREE_RADIUS = 0.3     # [m] an island whose outline lies within this of its centre is a tree to bend round
WIDENINGS = (0.1, 0.15, 0.2, 0.25)   # [m] the bend's circle beyond the hugging ring's, least first
                                     # (at most a spacing less the overlap: the swaths still meet)


@dataclass(frozen=True, eq=False)
class Tree:
    """A small island the lanes bend round: its centre, the radius of a base_link circle round
    it with the body's side ``body_clearance`` off its outline everywhere, its outline, the
    domain's hole round it (the lap ring that the bends replace), and the hugging ring
    (base_link with the body's side ``body_clearance`` off the outline itself, as island ring 0)
    in polar form about the centre: angles (ascending) and radii."""

    centre: tuple
    base_radius: float
    hull: object
    hole: list
    hug_angles: np.ndarray
    hug_radii: np.ndarray

    def hug_radius(self, theta):
        """The hugging ring's distance from the centre in direction ``theta`` (map frame)."""
        return np.interp(np.mod(theta, 2 * math.pi), self.hug_angles, self.hug_radii, period=2 * math.pi)


def find_trees(obstacles, holes, safety, side, hole_reach, max_radius=TREE_RADIUS, margin=0.01):
    """The islands among ``obstacles`` (obstacles the body, ``side`` wide, cannot pass between
    are one) lying inside ``safety`` whose outline is within ``max_radius`` of its centre and
    whose domain hole (one of the ring lists ``holes``) is its own: it holds no other obstacle
    and lies within ``hole_reach`` of the outline (a hole merged with a no-go area's is not)."""
    if obstacles is None or obstacles.is_empty:
        return []
    trees = []
    for group in polygons_of(grow(obstacles, side)):
        hull = obstacles.intersection(group).convex_hull
        if not hull.within(safety):
            continue
        c = hull.centroid
        radius = max(math.hypot(x - c.x, y - c.y) for x, y in np.asarray(hull.exterior.coords))
        if radius > max_radius:
            continue
        around = [h for h in holes if Polygon(h).contains(hull)]
        if (len(around) != 1 or not obstacles.intersection(Polygon(around[0])).within(group)
                or not Polygon(around[0]).within(grow(hull, hole_reach))):
            continue
        ring = np.asarray(grow(hull, side + margin / 2).exterior.coords)[:-1] - (c.x, c.y)
        angles = np.mod(np.arctan2(ring[:, 1], ring[:, 0]), 2 * math.pi)
        order = np.argsort(angles)
        trees.append(Tree((c.x, c.y), radius + side + margin, hull, around[0], angles[order],
                          np.hypot(ring[:, 0], ring[:, 1])[order]))
    return trees


def _arc(centre, radius, a0, a1, step=ARC_STEP):
    """Points from angle a0 to a1 (either way) on a circle, with the heading of a robot driving
    along it, the first point left out."""
    n = max(2, int(math.ceil(abs(a1 - a0) * radius / step)))
    angles = np.linspace(a0, a1, n + 1)[1:]
    turn = 1.0 if a1 > a0 else -1.0
    return [((centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a)), a + turn * math.pi / 2)
            for a in angles]


def _looped_arc(radius, loop_radius, a0, a1, step=ARC_STEP):
    """Clockwise from angle a0 round the whole circle and on to a1 (a1 < a0 + 2 pi is passed
    once more): spiralling in from ``radius`` to the ring ``loop_radius`` (a function of the
    angle) over the first quarter turn, out again over the last, with the heading of a robot
    driving along; the first point left out. The two spirals lie over the same quarter, in
    opposite senses, so the whole ring is driven but for a sliver there (half the widening at
    its middle)."""
    a1 -= 2 * math.pi
    sweep = a0 - a1
    n = max(8, int(math.ceil(sweep * radius / step)))
    s = np.linspace(0.0, sweep, n + 1)
    quarter = math.pi / 2
    t = np.clip(np.minimum(s, sweep - s) / quarter, 0.0, 1.0)
    angles = a0 - s
    r = radius - (radius - loop_radius(angles)) * (3 * t ** 2 - 2 * t ** 3)
    pts = np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1)
    d = np.gradient(pts, axis=0)
    headings = np.arctan2(d[:, 1], d[:, 0])
    headings[0], headings[-1] = angles[0] - quarter, angles[-1] - quarter
    return [((float(x), float(y)), float(h)) for (x, y), h in zip(pts[1:], headings[1:])]


def bend(offset, base_radius, fillet, loop_radius=None):
    """base_link's way past a tree at the origin for a lane line at ``offset`` (y, the lane
    running along +x), on a circle of ``base_radius`` joined by fillets of radius ``fillet``:
    [(point, heading)] from where it leaves the line to where it is back on it (both
    included), [] when the line is far enough off. It passes on the side of the line
    (``offset`` 0 passes left); with ``loop_radius`` (the ring's radius as a function of the
    angle, in this frame before the side is chosen) it goes once round the tree on that ring on
    the way (``_looped_arc``)."""
    side = 1.0 if offset >= 0.0 else -1.0
    e = abs(offset)
    if e >= base_radius:
        return []
    fx = -math.sqrt((base_radius + fillet) ** 2 - (e + fillet) ** 2)
    f1 = (fx, e + fillet)
    to_tree = math.atan2(-f1[1], -f1[0])        # from the fillet's centre to the tree's
    first = [((fx, e), 0.0)] + _arc(f1, fillet, -math.pi / 2, to_tree)
    psi1 = math.atan2(first[-1][0][1], first[-1][0][0])   # the tangent point, seen from the tree
    circle = (_arc((0.0, 0.0), base_radius, psi1, math.pi - psi1) if loop_radius is None
              else _looped_arc(base_radius, loop_radius, psi1, math.pi - psi1))
    # back onto the line: the first fillet mirrored across the tree's centre line
    back = [((-x, y), -h) for (x, y), h in reversed(first[:-1])]
    way = first + circle + back
    return [((x, side * y), side * h) for (x, y), h in way]


def reach(offset, base_radius, fillet):
    """How far along the lane before and after the tree's centre the bend leaves the line (0
    when the line passes clear)."""
    e = abs(offset)
    if e >= base_radius:
        return 0.0
    return math.sqrt((base_radius + fillet) ** 2 - (e + fillet) ** 2)


def bend_on_lane(tree_local, base_v, heading_sign, base_radius, fillet, cutter, hug=None):
    """The bend for a lane in the lane frame (x along the lane): base_link on the line
    ``base_v``, travelling towards +x (``heading_sign`` 1) or -x (-1), round the tree at
    ``tree_local`` (circle ``base_radius``, fillets ``fillet``, a loop round the ring ``hug`` if
    given: its radius as a function of the lane frame's angle). Returns [(disc point, yaw, base point)] in the lane frame (yaw in it), [] when the
    line passes clear."""
    cx, cy = tree_local
    # the normalised frame: travel along +x, the tree at the origin
    offset = heading_sign * (base_v - cy)
    side = 1.0 if offset >= 0.0 else -1.0

    def loop_radius(psi):   # an angle before the side's mirror and the lane's direction -> lane frame
        return hug(np.arctan2(heading_sign * side * np.sin(psi), heading_sign * np.cos(psi)))

    way = bend(offset, base_radius, fillet, loop_radius if hug is not None else None)
    out = []
    for (x, y), h in way:
        base = (cx + heading_sign * x, cy + heading_sign * y)
        yaw = h + (0.0 if heading_sign > 0 else math.pi)
        c, s = math.cos(yaw), math.sin(yaw)
        disc = (base[0] + c * cutter.x - s * cutter.y, base[1] + s * cutter.x + c * cutter.y)
        out.append((disc, yaw, base))
    return out

