"""The thesis's scan filters (4.2.4): sector assignment, best_or_mean, near range, gap interpolation.

Ranges are in metres; 0.0 means "no value" as in the thesis (the driver publishes it as +inf).
Arrays are indexed by ray (turret step) in sweep order, from the first ray at ``angle_min``.
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SectorLayout:
    """Which ray each sensor's reading at a turret step belongs to.

    The IR sensor looks along the turret's axis; the left ultrasonic sensor looks
    ``us_offset_steps`` further left (higher ray index), the right one as far to the right. So
    the left sensor never sees sector 1 (the first ``us_offset_steps`` rays) and the right one
    never sees sector 3 (the last ones).
    """
    ray_count: int
    us_offset_steps: int

    @classmethod
    def from_angles(cls, ray_count: int, step_angle: float, us_offset: float) -> "SectorLayout":
        return cls(ray_count, int(round(us_offset / step_angle)))

    def left_ray(self, step):
        return np.asarray(step) + self.us_offset_steps

    def right_ray(self, step):
        return np.asarray(step) - self.us_offset_steps

    def sector(self, ray):
        """1, 2 or 3 (thesis table in 4.2.4) for ray indices."""
        ray = np.asarray(ray)
        return np.where(ray < self.us_offset_steps, 1,
                        np.where(ray >= self.ray_count - self.us_offset_steps, 3, 2))


def best_or_mean(a: float, b: float, eps: float, weight: float, ir_min_range: float = 0.4) -> float:
    """Thesis listing 4.4: fuse an IR range ``a`` with an ultrasonic range ``b``.

    Below ``ir_min_range`` the IR curve folds over, so a near ultrasonic echo wins; a missing
    value (0) yields the other; close values are blended with ``weight`` for ``a``; otherwise
    the IR value, the narrower beam, is kept.
    """
    if 0 < b < ir_min_range:
        return b
    if a == 0 and b == 0:
        return 0.0
    if a == 0:
        return b
    if b == 0:
        return a
    if a - eps < b < a + eps:
        return weight * a + (1.0 - weight) * b
    return a


def best_or_mean_array(a, b, eps: float, weight: float, ir_min_range: float = 0.4) -> np.ndarray:
    """:func:`best_or_mean` element-wise over arrays."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    out = np.where((a - eps < b) & (b < a + eps), weight * a + (1.0 - weight) * b, a)
    out = np.where(b == 0, a, out)
    out = np.where(a == 0, b, out)
    return np.where((0 < b) & (b < ir_min_range), b, out)


def fuse_sweep(ir, us_left, us_right, layout: SectorLayout, eps: float, weight: float,
               ir_min_range: float = 0.4, us_fill_max_range: float = math.inf,
               us_support_window: int = 0, us_support_tolerance: float = 0.1) -> np.ndarray:
    """The pre-filter: put each reading of a sweep on its ray and fuse them per ray.

    ``ir``, ``us_left``, ``us_right`` are per turret step (index = step). Each ray starts with its
    IR range; the right sensor's reading for it (taken ``us_offset_steps`` later) and the left
    sensor's (taken as many steps earlier) are merged in with :func:`best_or_mean`.

    Two guards beyond the thesis, both off by default (the thesis's behaviour): an ultrasonic
    reading stands in for a missing IR value only below ``us_fill_max_range`` (outdoors the
    cone's lower edge hits the grass from about 1.2 m, and where the IR beam sees nothing those
    echoes would be taken as obstacles); and a ray whose range comes from ultrasound alone (no IR
    value, or a near echo overriding it) is kept only if another ray within
    ``us_support_window`` rays has a range within ``us_support_tolerance`` of it: a real object
    fills the 15 deg cone over many consecutive rays, a droplet or grass echo is one reading.
    """
    ir = np.asarray(ir, dtype=float)
    n = layout.ray_count
    k = layout.us_offset_steps
    right_on_ray = np.zeros(n)
    left_on_ray = np.zeros(n)
    if k < n:
        right_on_ray[:n - k] = np.asarray(us_right, dtype=float)[k:n]
        left_on_ray[k:] = np.asarray(us_left, dtype=float)[:n - k]
    ir = ir[:n]
    no_ir = ir <= 0
    for us in (right_on_ray, left_on_ray):
        us[no_ir & (us >= us_fill_max_range)] = 0.0
    fused = best_or_mean_array(ir, right_on_ray, eps, weight, ir_min_range)
    fused = best_or_mean_array(fused, left_on_ray, eps, weight, ir_min_range)
    ultrasonic_only = (fused > 0) & (no_ir | ((fused < ir_min_range) & (fused != ir)))
    if us_support_window > 0 and ultrasonic_only.any():
        fused[ultrasonic_only & ~_supported(fused, us_support_window, us_support_tolerance)] = 0.0
    return fused


def _supported(ranges: np.ndarray, window: int, tolerance: float) -> np.ndarray:
    """Whether each ray has a neighbour within ``window`` rays at a range within ``tolerance``."""
    n = len(ranges)
    padded = np.concatenate([np.zeros(window), ranges, np.zeros(window)])
    support = np.zeros(n, dtype=bool)
    for d in range(1, window + 1):
        for shifted in (padded[window - d:window - d + n], padded[window + d:window + d + n]):
            support |= (shifted > 0) & (np.abs(shifted - ranges) <= tolerance)
    return support


def near_range_filter(ranges, threshold: float = 0.8, window: int = 2) -> np.ndarray:
    """Thesis 4.2.4 "Nahbereichsfilter": range does not change within +/-1 deg (``window``
    rays), so a value below ``threshold`` whose non-zero neighbours within the window, on both
    sides, are all above it is an ultrasonic widening artefact and is set to 0."""
    r = np.asarray(ranges, dtype=float)
    out = r.copy()
    n = len(r)
    if n == 0 or window < 1:
        return out
    padded = np.concatenate([np.zeros(window), r, np.zeros(window)])
    left = np.stack([padded[window - d:window - d + n] for d in range(1, window + 1)])
    right = np.stack([padded[window + d:window + d + n] for d in range(1, window + 1)])

    def surrounded(side):
        valid = side > 0
        return valid.any(axis=0) & np.all(~valid | (side > threshold), axis=0)

    out[(r > 0) & (r < threshold) & surrounded(left) & surrounded(right)] = 0.0
    return out


def chord_ranges(r_start: float, r_end: float, steps: int, step_angle: float) -> np.ndarray:
    """Ranges of the ``steps - 1`` rays between two valid rays ``steps`` apart where they cross
    the straight chord joining the two measured points (thesis 4.2.4, figure 4.8).

    The thesis solves the triangle sensor-A-C with the law of cosines for the chord and the law
    of sines for the angles; this is the same intersection in closed form:
    r(phi) = r_s r_e sin(beta) / (r_s sin(phi) + r_e sin(beta - phi)), phi from the start ray.
    """
    beta = steps * step_angle
    phi = np.arange(1, steps) * step_angle
    return r_start * r_end * math.sin(beta) / (r_start * np.sin(phi) + r_end * np.sin(beta - phi))


def interpolate_gaps(ranges, step_angle: float, max_steps: int = 10) -> np.ndarray:
    """Fill runs of 0 between two valid rays at most ``max_steps`` apart: the mean of the two
    for a single missing ray, the chord construction for longer gaps. Gaps at the ends of the
    scan and longer ones stay 0."""
    out = np.asarray(ranges, dtype=float).copy()
    valid = np.flatnonzero(out > 0)
    if len(valid) < 2:
        return out
    apart = np.diff(valid)
    for start, steps in zip(valid[:-1][(apart > 1) & (apart <= max_steps)],
                            apart[(apart > 1) & (apart <= max_steps)]):
        a, c = out[start], out[start + steps]
        if steps == 2:
            out[start + 1] = 0.5 * (a + c)
        else:
            out[start + 1:start + steps] = chord_ranges(a, c, steps, step_angle)
    return out
