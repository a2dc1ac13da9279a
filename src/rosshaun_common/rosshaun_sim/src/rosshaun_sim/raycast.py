"""Vectorised 2D ray casting over a world's :class:`~rosshaun_sim.world.Geometry`.

Rays run in the map frame's x-y plane at a sensor height above the ground; an obstacle is hit
only if its top is above that height (a 10 cm border stone is below a 38 cm scan plane). All
rays of one call are intersected with all segments and circles at once (arrays of shape
(rays, obstacles)), so there is no per-ray Python loop.
"""
from typing import NamedTuple

import numpy as np

NO_HIT = -1


class RayHits(NamedTuple):
    """Result of :func:`cast_rays`, one entry per ray.

    ranges:    distance to the first hit [m]; ``inf`` where nothing is hit within max_range
    surface:   index into :data:`rosshaun_sim.world.SURFACES` of the surface hit, ``NO_HIT`` (-1) if none
    obstacle:  index into ``geometry.names`` of the obstacle hit, ``NO_HIT`` if none
    incidence: angle between the ray and the surface normal at the hit [rad], 0 = head-on,
               pi/2 = grazing; ``nan`` where nothing is hit
    normal:    heading of the surface normal at the hit, on the side the ray came from [rad]
               (map frame); ``nan`` where nothing is hit
    """
    ranges: np.ndarray
    surface: np.ndarray
    obstacle: np.ndarray
    incidence: np.ndarray
    normal: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        return self.surface != NO_HIT


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def cast_rays(geometry, origin, angles, max_range: float, sensor_height: float,
              skip_surfaces=(), circles: bool = True) -> RayHits:
    """Cast rays from ``origin`` in the directions ``angles`` (map frame, radians).

    ``origin`` is one point (2,) or one point per ray (N, 2); ``angles`` is (N,). Obstacles whose
    top is at or below ``sensor_height`` [m] are not hit. Surfaces in ``skip_surfaces`` (indices)
    are transparent: rays pass through them. ``circles=False`` casts against segments only.
    Returns :class:`RayHits`.
    """
    angles = np.atleast_1d(np.asarray(angles, dtype=float))
    n = angles.shape[0]
    origin = np.asarray(origin, dtype=float)
    if origin.ndim == 1:
        ox = np.full((n, 1), origin[0])
        oy = np.full((n, 1), origin[1])
    else:
        ox, oy = origin[:, 0:1], origin[:, 1:2]
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    g = geometry.taller_than(sensor_height)

    best = np.full(n, np.inf)
    surface = np.full(n, NO_HIT, dtype=int)
    obstacle = np.full(n, NO_HIT, dtype=int)
    normal = np.full(n, np.nan)
    rows = np.arange(n)

    seg_keep = ~np.isin(g.seg_surface, skip_surfaces) if len(skip_surfaces) else slice(None)
    a, b = g.seg_a[seg_keep], g.seg_b[seg_keep]
    if len(a):
        ex, ey = (b[:, 0] - a[:, 0])[None, :], (b[:, 1] - a[:, 1])[None, :]
        wx, wy = a[:, 0][None, :] - ox, a[:, 1][None, :] - oy
        denom = _cross(dx, dy, ex, ey)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = _cross(wx, wy, ex, ey) / denom
            u = _cross(wx, wy, dx, dy) / denom
        ok = (np.abs(denom) > 1e-12) & (t >= 0.0) & (u >= 0.0) & (u <= 1.0) & (t <= max_range)
        t = np.where(ok, t, np.inf)
        j = np.argmin(t, axis=1)
        tj = t[rows, j]
        better = tj < best
        best = np.where(better, tj, best)
        surface = np.where(better, g.seg_surface[seg_keep][j], surface)
        obstacle = np.where(better, g.seg_object[seg_keep][j], obstacle)
        nx, ny = -ey[0, j], ex[0, j]
        facing = nx * dx[:, 0] + ny * dy[:, 0] > 0  # flip the normal to the ray's side
        seg_normal = np.arctan2(np.where(facing, -ny, ny), np.where(facing, -nx, nx))
        normal = np.where(better, seg_normal, normal)

    circ_keep = ~np.isin(g.circ_surface, skip_surfaces) if len(skip_surfaces) else slice(None)
    c, r = g.circ_center[circ_keep], g.circ_radius[circ_keep]
    if circles and len(c):
        fx, fy = ox - c[:, 0][None, :], oy - c[:, 1][None, :]
        bq = fx * dx + fy * dy
        cq = fx * fx + fy * fy - (r * r)[None, :]
        disc = bq * bq - cq
        root = np.sqrt(np.maximum(disc, 0.0))
        t = np.where(cq > 0, -bq - root, -bq + root)  # from inside a circle: the far wall
        ok = (disc >= 0) & (t >= 0) & (t <= max_range)
        t = np.where(ok, t, np.inf)
        j = np.argmin(t, axis=1)
        tj = t[rows, j]
        better = tj < best
        best = np.where(better, tj, best)
        surface = np.where(better, g.circ_surface[circ_keep][j], surface)
        obstacle = np.where(better, g.circ_object[circ_keep][j], obstacle)
        with np.errstate(invalid="ignore"):
            hx = fx[rows, j] + tj * dx[:, 0]
            hy = fy[rows, j] + tj * dy[:, 0]
            inside = cq[rows, j] < 0
            circ_normal = np.arctan2(np.where(inside, -hy, hy), np.where(inside, -hx, hx))
        normal = np.where(better, circ_normal, normal)

    return RayHits(best, surface, obstacle, angle_to_normal(angles, normal), normal)


def angle_to_normal(headings, normal) -> np.ndarray:
    """Angle [rad, 0..pi/2] between directions ``headings`` and surface normals ``normal``
    (either orientation); ``nan`` where ``normal`` is nan. A cone's axis uses it for specular echoes."""
    with np.errstate(invalid="ignore"):
        return np.arccos(np.clip(np.abs(np.cos(np.asarray(normal) - np.asarray(headings))), 0.0, 1.0))


def cone_angles(axis: float, opening: float, rays: int) -> np.ndarray:
    """``rays`` directions spread evenly across a cone of full ``opening`` [rad] around ``axis``."""
    if rays == 1:
        return np.array([axis])
    return axis + np.linspace(-opening / 2.0, opening / 2.0, rays)
