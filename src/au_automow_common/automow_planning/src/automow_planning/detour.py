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

FILLETS = (0.4, 0.6, 0.9, 1.3, 2.0, 3.0)   # [m] base_link's arcs off and back onto the lane line, tightest
                                          # first (0.4 m: 0.3 m/s at 0.75 rad/s); the first whose bend
                                          # keeps the body clear is taken (the bumper leads the axle)
ARC_STEP = 0.05       # [m] between the points of the arcs
TREE_RADIUS = 0.3     # [m] an island whose outline lies within this of its centre is a tree to bend round
WIDENINGS = (0.1, 0.15, 0.2, 0.25)   # [m] the bend's circle beyond the hugging ring's, least first
                                     # (at most a spacing less the overlap: the swaths still meet)


@dataclass(frozen=True)
class Tree:
    """A small island the lanes bend round: its centre, the hugging ring's base_link radius (the
    body's side ``body_clearance`` off its outline), its outline, and the domain's hole round it
    (the lap ring that the bends replace)."""

    centre: tuple
    base_radius: float
    hull: object
    hole: list


def find_trees(obstacles, holes, safety, side, max_radius=TREE_RADIUS, margin=0.01):
    """The islands among ``obstacles`` (obstacles the body, ``side`` wide, cannot pass between
    are one) lying inside ``safety`` whose outline is within ``max_radius`` of its centre and
    whose domain hole (one of the ring lists ``holes``) holds nothing else."""
    from automow_maps.geometry import grow, polygons_of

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
        if len(around) != 1 or not obstacles.intersection(Polygon(around[0])).within(group):
            continue
        trees.append(Tree((c.x, c.y), radius + side + margin, hull, around[0]))
    return trees


def _arc(centre, radius, a0, a1, step=ARC_STEP):
    """Points from angle a0 to a1 (either way) on a circle, with the heading of a robot driving
    along it, the first point left out."""
    n = max(2, int(math.ceil(abs(a1 - a0) * radius / step)))
    angles = np.linspace(a0, a1, n + 1)[1:]
    turn = 1.0 if a1 > a0 else -1.0
    return [((centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a)), a + turn * math.pi / 2)
            for a in angles]


def bend(offset, base_radius, fillet):
    """base_link's way past a tree at the origin for a lane line at ``offset`` (y, the lane
    running along +x), on a circle of ``base_radius`` joined by fillets of radius ``fillet``:
    [(point, heading)] from where it leaves the line to where it is back on it (both
    included), [] when the line is far enough off. It passes on the side of the line
    (``offset`` 0 passes left)."""
    side = 1.0 if offset >= 0.0 else -1.0
    e = abs(offset)
    if e >= base_radius:
        return []
    fx = -math.sqrt((base_radius + fillet) ** 2 - (e + fillet) ** 2)
    f1 = (fx, e + fillet)
    to_tree = math.atan2(-f1[1], -f1[0])        # from the fillet's centre to the tree's
    first = [((fx, e), 0.0)] + _arc(f1, fillet, -math.pi / 2, to_tree)
    psi1 = math.atan2(first[-1][0][1], first[-1][0][0])   # the tangent point, seen from the tree
    circle = _arc((0.0, 0.0), base_radius, psi1, math.pi - psi1)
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


def bend_on_lane(tree_local, base_v, heading_sign, base_radius, fillet, cutter):
    """The bend for a lane in the lane frame (x along the lane): base_link on the line
    ``base_v``, travelling towards +x (``heading_sign`` 1) or -x (-1), round the tree at
    ``tree_local`` (circle ``base_radius``, fillets ``fillet``). Returns [(disc point, yaw, base point)] in the lane frame (yaw in it), []
    when the line passes clear."""
    cx, cy = tree_local
    # the normalised frame: travel along +x, the tree at the origin
    way = bend(heading_sign * (base_v - cy), base_radius, fillet)
    out = []
    for (x, y), h in way:
        base = (cx + heading_sign * x, cy + heading_sign * y)
        yaw = h + (0.0 if heading_sign > 0 else math.pi)
        c, s = math.cos(yaw), math.sin(yaw)
        disc = (base[0] + c * cutter.x - s * cutter.y, base[1] + s * cutter.x + c * cutter.y)
        out.append((disc, yaw, base))
    return out

