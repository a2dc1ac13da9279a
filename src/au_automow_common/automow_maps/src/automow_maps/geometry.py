"""Polygon cleaning and buffering for the lawn zones (Shapely 1.8 and 2.x, no ROS).

Every polygon a person records by driving is cleaned the same way before use: at least three
distinct corners, winding normalised to counter-clockwise (so a margin never flips with the
recording direction), and a self-intersecting outline repaired with a warning. Offsets are true
polygon buffers with round joins, so the margin is the same along edges and at sharp corners::

    >>> square = clean_polygon([(0, 0), (0, 4), (4, 4), (4, 0)], "demo")  # recorded clockwise
    >>> round(shrink(square, 1.0).area, 6)
    4.0
"""
import logging

import numpy as np
from shapely.geometry import GeometryCollection, MultiPolygon, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

try:  # Shapely >= 1.8 has make_valid; older ones fall back to buffer(0) below.
    from shapely.validation import make_valid as _make_valid
except ImportError:  # pragma: no cover - depends on the installed Shapely
    _make_valid = None

_LOG = logging.getLogger(__name__)

# Segments per quarter circle of a round buffer join: the chord sags at most
# 1 - cos(pi / 64) = 0.12 % of the offset below the true arc.
QUAD_SEGS = 16


class ZoneError(ValueError):
    """A polygon cannot be used: too few corners, or nothing left after cleaning or buffering."""


def polygons_of(geom):
    """The polygons of a Polygon, MultiPolygon or GeometryCollection (anything else dropped)."""
    if geom is None or geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        return [geom]
    if isinstance(geom, (MultiPolygon, GeometryCollection)):
        out = []
        for part in geom.geoms:
            out.extend(polygons_of(part))
        return out
    return []


def as_area(geom):
    """``geom`` reduced to its areal part: a Polygon, a MultiPolygon, or an empty Polygon."""
    parts = [orient(p, 1.0) for p in polygons_of(geom) if p.area > 0.0]
    if not parts:
        return Polygon()
    if len(parts) == 1:
        return parts[0]
    return MultiPolygon(parts)


def _repair(poly):
    if _make_valid is not None:
        return _make_valid(poly)
    return poly.buffer(0)


def clean_polygon(points, name, warn=_LOG.warning):
    """A valid, counter-clockwise polygon (or multipolygon, for a figure-eight) from recorded
    corners. Raises ZoneError naming ``name`` for fewer than three distinct corners or no area."""
    pts = []
    for p in points:
        try:
            x, y = float(p[0]), float(p[1])
        except (TypeError, ValueError, IndexError) as e:
            raise ZoneError(f"{name}: corner {p!r} is not an (x, y) pair") from e
        if not pts or (x, y) != pts[-1]:
            pts.append((x, y))
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts.pop()
    if len(set(pts)) < 3:
        raise ZoneError(f"{name}: needs at least 3 distinct corners, got {len(set(pts))}")
    poly = Polygon(pts)
    if not poly.is_valid:
        warn(f"{name}: outline crosses itself; repaired (check the recorded corners)")
        poly = _repair(poly)
    area = as_area(poly)
    if area.is_empty:
        raise ZoneError(f"{name}: the corners enclose no area (all on one line?)")
    return area


def shrink(geom, distance):
    """Everything of ``geom`` at least ``distance`` inside its outline (round joins)."""
    if distance == 0.0:
        return as_area(geom)
    return as_area(geom.buffer(-distance, QUAD_SEGS))


def grow(geom, distance):
    """Everything within ``distance`` of ``geom`` (round joins)."""
    if distance == 0.0:
        return as_area(geom)
    return as_area(geom.buffer(distance, QUAD_SEGS))


def union(geoms):
    geoms = [g for g in geoms if g is not None and not g.is_empty]
    if not geoms:
        return Polygon()
    return as_area(unary_union(geoms))


def rings_of(geom):
    """Every ring (exteriors, then holes) of ``geom``'s polygons as lists of (x, y), closed."""
    rings = []
    for poly in polygons_of(geom):
        rings.append(list(poly.exterior.coords))
        rings.extend(list(r.coords) for r in poly.interiors)
    return rings


def contains_points(geom, xs, ys):
    """Boolean array: which points (xs, ys) lie inside ``geom`` (even-odd rule over all rings,
    vectorised with numpy; a point exactly on an edge may go either way)."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    inside = np.zeros(xs.shape, dtype=bool)
    for ring in rings_of(geom):
        pts = np.asarray(ring, dtype=float)
        x0, y0 = pts[:-1, 0], pts[:-1, 1]
        x1, y1 = pts[1:, 0], pts[1:, 1]
        for ax, ay, bx, by in zip(x0, y0, x1, y1):
            if ay == by:
                continue
            crosses = (ay > ys) != (by > ys)
            x_cross = ax + (ys - ay) * (bx - ax) / (by - ay)
            inside ^= crosses & (xs < x_cross)
    return inside
