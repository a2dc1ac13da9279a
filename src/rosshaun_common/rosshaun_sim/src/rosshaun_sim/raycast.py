"""Vectorised 2D ray casting over a world's :class:`~rosshaun_sim.world.Geometry`.

Rays run in the map frame's x-y plane at a sensor height above the ground; an obstacle is hit
only if its top is above that height (a 10 cm border stone is below a 38 cm scan plane). All
rays of one call are intersected with all segments and circles at once (arrays of shape
(rays, obstacles)), so there is no per-ray Python loop.
"""
import os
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


def cast_rays(geometry, origin, angles, max_range: float, sensor_height: float,
              skip_surfaces=(), circles: bool = True) -> RayHits:
    """Cast rays from ``origin`` in the directions ``angles`` (map frame, radians).

    ``origin`` is one point (2,) or one point per ray (N, 2); ``angles`` is (N,). Obstacles whose
    top is at or below ``sensor_height`` [m] are not hit. Surfaces in ``skip_surfaces`` (indices)
    are transparent: rays pass through them. ``circles=False`` casts against segments only.
    Returns :class:`RayHits`.

    Uses the compiled kernel when numba is available (a few calls of this per physics step are
    the simulator's hot path; numpy's per-call overhead dominates for tens of rays), else the
    numpy implementation; both give the same results (tested).
    """
    if _kernel is None:
        return cast_rays_numpy(geometry, origin, angles, max_range, sensor_height, skip_surfaces, circles)
    angles = np.asarray(angles, dtype=np.float64).reshape(-1)
    n = angles.shape[0]
    origin = np.asarray(origin, dtype=np.float64)
    if origin.ndim == 1:
        origin = np.broadcast_to(origin, (n, 2))
    g = geometry.taller_than(sensor_height)
    if len(skip_surfaces):
        g = g.without_surfaces(skip_surfaces)
    # outputs are allocated here: arrays returned from a compiled function cost a dtype unpickle each
    best, normal = np.empty(n), np.empty(n)
    surface, obstacle = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    _kernel(np.ascontiguousarray(origin), angles, float(max_range), g.seg_a, g.seg_e, g.seg_normal, g.seg_surface,
            g.seg_object, g.circ_center if circles else _NO_CIRCLES, g.circ_radius if circles else _NO_RADII,
            g.circ_surface, g.circ_object, best, surface, obstacle, normal)
    return RayHits(best, surface, obstacle, angle_to_normal(angles, normal), normal)


_NO_CIRCLES = np.zeros((0, 2))
_NO_RADII = np.zeros(0)


def _cast_kernel(origin, angles, max_range, seg_a, seg_e, seg_normal, seg_surface, seg_object,
                 circ_center, circ_radius, circ_surface, circ_object, best, surface, obstacle, normal):
    """Fills best, surface, obstacle, normal (length N) in place."""
    n = angles.shape[0]
    for i in range(n):
        best[i] = np.inf
        surface[i] = NO_HIT
        obstacle[i] = NO_HIT
        normal[i] = np.nan
        ox, oy = origin[i, 0], origin[i, 1]
        dx, dy = np.cos(angles[i]), np.sin(angles[i])
        for k in range(seg_a.shape[0]):
            ex, ey = seg_e[k, 0], seg_e[k, 1]
            den = dx * ey - dy * ex
            if den == 0.0:
                continue
            wx, wy = seg_a[k, 0] - ox, seg_a[k, 1] - oy
            t = (wx * ey - wy * ex) / den
            u = (wx * dy - wy * dx) / den
            if t >= 0.0 and 0.0 <= u <= 1.0 and t <= max_range and t < best[i]:
                best[i] = t
                surface[i] = seg_surface[k]
                obstacle[i] = seg_object[k]
                nx, ny = seg_normal[k, 0], seg_normal[k, 1]
                if nx * dx + ny * dy > 0:
                    nx, ny = -nx, -ny
                normal[i] = np.arctan2(ny, nx)
        for k in range(circ_center.shape[0]):
            fx, fy = ox - circ_center[k, 0], oy - circ_center[k, 1]
            b = fx * dx + fy * dy
            c = fx * fx + fy * fy - circ_radius[k] * circ_radius[k]
            disc = b * b - c
            if disc < 0.0:
                continue
            root = np.sqrt(disc)
            t = -b - root if c > 0 else -b + root
            if t >= 0.0 and t <= max_range and t < best[i]:
                best[i] = t
                surface[i] = circ_surface[k]
                obstacle[i] = circ_object[k]
                hx, hy = fx + t * dx, fy + t * dy
                if c < 0:
                    hx, hy = -hx, -hy
                normal[i] = np.arctan2(hy, hx)


def _compile():
    if os.environ.get("ROSSHAUN_SIM_NO_NUMBA"):
        return None
    try:
        import numba
    except ImportError:
        return None
    return numba.njit(cache=True, nogil=True)(_cast_kernel)


_kernel = _compile()


def cast_rays_numpy(geometry, origin, angles, max_range: float, sensor_height: float,
                    skip_surfaces=(), circles: bool = True) -> RayHits:
    """Cast rays from ``origin`` in the directions ``angles`` (map frame, radians).

    ``origin`` is one point (2,) or one point per ray (N, 2); ``angles`` is (N,). Obstacles whose
    top is at or below ``sensor_height`` [m] are not hit. Surfaces in ``skip_surfaces`` (indices)
    are transparent: rays pass through them. ``circles=False`` casts against segments only.
    Returns :class:`RayHits`.
    """
    angles = np.asarray(angles, dtype=float).reshape(-1)
    n = angles.shape[0]
    origin = np.asarray(origin, dtype=float)
    if origin.ndim == 1:
        ox, oy = float(origin[0]), float(origin[1])  # broadcast as scalars
    else:
        ox, oy = origin[:, 0:1], origin[:, 1:2]
    cos_a, sin_a = np.cos(angles), np.sin(angles)
    dx, dy = cos_a[:, None], sin_a[:, None]
    g = geometry.taller_than(sensor_height)
    if len(skip_surfaces):
        g = g.without_surfaces(skip_surfaces)
    rows = np.arange(n)

    with np.errstate(divide="ignore", invalid="ignore"):
        if not len(g.seg_a):
            best = np.full(n, np.inf)
            surface = np.full(n, NO_HIT, dtype=int)
            obstacle = np.full(n, NO_HIT, dtype=int)
            normal = np.full(n, np.nan)
        else:
            ex, ey = g.seg_e[:, 0], g.seg_e[:, 1]
            wx, wy = g.seg_a[:, 0] - ox, g.seg_a[:, 1] - oy
            inv = 1.0 / (dx * ey - dy * ex)            # parallel rays: inf / nan, rejected below
            t = (wx * ey - wy * ex) * inv
            u = (wx * dy - wy * dx) * inv
            t[~((t >= 0.0) & (u >= 0.0) & (u <= 1.0) & (t <= max_range))] = np.inf
            j = np.argmin(t, axis=1)
            best = t[rows, j]
            hit = best < np.inf
            surface = np.where(hit, g.seg_surface[j], NO_HIT)
            obstacle = np.where(hit, g.seg_object[j], NO_HIT)
            # the segment's normal, flipped to the side the ray came from
            nx, ny = g.seg_normal[j, 0], g.seg_normal[j, 1]
            flip = nx * cos_a + ny * sin_a > 0
            normal = np.where(hit, np.arctan2(np.where(flip, -ny, ny), np.where(flip, -nx, nx)), np.nan)

        if circles and len(g.circ_center):
            fx, fy = ox - g.circ_center[:, 0], oy - g.circ_center[:, 1]
            bq = fx * dx + fy * dy
            cq = fx * fx + fy * fy - g.circ_radius * g.circ_radius
            root = np.sqrt(bq * bq - cq)               # nan: the ray's line misses the circle
            t = np.where(cq > 0, -bq - root, -bq + root)  # from inside a circle: the far wall
            t[~((t >= 0) & (t <= max_range))] = np.inf
            j = np.argmin(t, axis=1)
            tj = t[rows, j]
            better = tj < best
            if better.any():
                best = np.where(better, tj, best)
                surface = np.where(better, g.circ_surface[j], surface)
                obstacle = np.where(better, g.circ_object[j], obstacle)
                fxj = fx[j] if np.ndim(fx) == 1 else fx[rows, j]
                fyj = fy[j] if np.ndim(fy) == 1 else fy[rows, j]
                hx, hy = fxj + tj * cos_a, fyj + tj * sin_a
                inside = cq[rows, j] < 0 if np.ndim(cq) == 2 else cq[j] < 0
                circ_normal = np.arctan2(np.where(inside, -hy, hy), np.where(inside, -hx, hx))
                normal = np.where(better, circ_normal, normal)

        incidence = angle_to_normal(angles, normal)
    return RayHits(best, surface, obstacle, incidence, normal)


def angle_to_normal(headings, normal) -> np.ndarray:
    """Angle [rad, 0..pi/2] between directions ``headings`` and surface normals ``normal``
    (either orientation); ``nan`` where ``normal`` is nan. A cone's axis uses it for specular echoes."""
    return np.arccos(np.minimum(np.abs(np.cos(np.asarray(normal) - np.asarray(headings))), 1.0))


def cone_angles(axis: float, opening: float, rays: int) -> np.ndarray:
    """``rays`` directions spread evenly across a cone of full ``opening`` [rad] around ``axis``."""
    if rays == 1:
        return np.array([axis])
    return axis + np.linspace(-opening / 2.0, opening / 2.0, rays)
