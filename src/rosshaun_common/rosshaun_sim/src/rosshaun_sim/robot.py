"""Differential-drive physics of Rosshaun: two stepper-driven wheels and a caster.

Input: commanded wheel angular velocities [rad/s] (what the Mega turns into step rates).
Output: the true pose of base_link in the map frame, the true wheel rotation, the steps the
controller issued (its only odometry), the bumper contact.

Error sources (all seeded, all configurable in :class:`RobotNoise`; ``RobotNoise.none()`` gives
exact kinematics):

* unequal wheel radii: each wheel's true radius is ``r * (1 + e)``;
* step loss under hard acceleration: a stepper follows its step rate only up to
  ``max_wheel_accel``; beyond it the wheel lags the commanded rate and the difference is steps
  issued (and counted) but never turned;
* longitudinal slip on grass growing with wetness, with a slowly varying random part per wheel;
* turn slip: in turns the tyres and caster scrub, so the body turns less than the wheel speeds
  say; the loss grows with wetness and has a random part.

Collisions: the footprint (chassis, wheels and bumper bar) may not overlap any obstacle taller
than ``climb_height``; a blocked move is cut at the contact (bisection), the wheels keep
turning. The bumper closes when an obstacle taller than the bumper's height above the ground
touches the bar.
"""
import math
import os
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from .world import Pose2D


@dataclass(frozen=True)
class RobotNoise:
    """Error model of the drive. Fractions are dimensionless, angles in rad, rates per second."""
    radius_tolerance: float = 0.0002     # each wheel's relative radius error, drawn uniformly in +/- this
    radius_error: Optional[Tuple[float, float]] = None   # (left, right) relative errors; overrides the draw
    max_wheel_accel: float = 8.0         # wheel acceleration the steppers follow without step loss [rad/s^2]
    slip_dry: float = 0.005              # mean longitudinal slip on dry grass
    slip_wet: float = 0.01               # extra longitudinal slip on fully wet grass
    slip_noise: float = 0.0007           # std of the random part of each wheel's slip (x (1 + wetness))
    slip_noise_tau: float = 2.0          # correlation time of the random slip [s]
    turn_slip_dry: float = 0.018         # fraction of the commanded yaw rate lost in turns, dry grass
    turn_slip_wet: float = 0.02          # extra fraction lost on fully wet grass
    turn_slip_noise: float = 0.003       # std of the random part of the turn slip

    @classmethod
    def none(cls) -> "RobotNoise":
        """Ideal kinematics: equal nominal radii, no step loss, no slip."""
        return cls(radius_tolerance=0.0, radius_error=(0.0, 0.0), max_wheel_accel=math.inf, slip_dry=0.0,
                   slip_wet=0.0, slip_noise=0.0, turn_slip_dry=0.0, turn_slip_wet=0.0, turn_slip_noise=0.0)

    def validate(self):
        for name in ("radius_tolerance", "slip_dry", "slip_wet", "slip_noise", "turn_slip_dry",
                     "turn_slip_wet", "turn_slip_noise"):
            v = getattr(self, name)
            if not (math.isfinite(v) and 0.0 <= v < 0.5):
                raise ValueError(f"RobotNoise.{name}: must be in [0, 0.5), got {v!r}")
        if not self.max_wheel_accel > 0:
            raise ValueError(f"RobotNoise.max_wheel_accel: must be > 0, got {self.max_wheel_accel!r}")
        if not self.slip_noise_tau > 0:
            raise ValueError(f"RobotNoise.slip_noise_tau: must be > 0, got {self.slip_noise_tau!r}")


def box_overlaps(geometry, pose: Pose2D, x0: float, x1: float, y0: float, y1: float) -> bool:
    """Whether the box [x0, x1] x [y0, y1] in the frame of ``pose`` overlaps any segment or circle."""
    if _box_kernel is not None:
        return _box_kernel(geometry.seg_a, geometry.seg_b, geometry.circ_center, geometry.circ_radius,
                           pose.x, pose.y, pose.yaw, x0, x1, y0, y1)
    return box_overlaps_numpy(geometry, pose, x0, x1, y0, y1)


def _box_loops(seg_a, seg_b, circ_center, circ_radius, px0, py0, yaw, x0, x1, y0, y1):
    """:func:`box_overlaps_numpy` as loops, for numba."""
    c, s = math.cos(yaw), math.sin(yaw)
    for k in range(seg_a.shape[0]):
        ax, ay = seg_a[k, 0] - px0, seg_a[k, 1] - py0
        bx, by = seg_b[k, 0] - px0, seg_b[k, 1] - py0
        p = (c * ax + s * ay, -s * ax + c * ay)
        q = (c * bx + s * by, -s * bx + c * by)
        tmin, tmax = 0.0, 1.0
        inside = True
        for axis in range(2):
            lo, hi = (x0, x1) if axis == 0 else (y0, y1)
            d = q[axis] - p[axis]
            if abs(d) < 1e-12:
                if p[axis] < lo or p[axis] > hi:
                    inside = False
                continue
            t1, t2 = (lo - p[axis]) / d, (hi - p[axis]) / d
            tmin = max(tmin, min(t1, t2))
            tmax = min(tmax, max(t1, t2))
        if inside and tmin <= tmax:
            return True
    for k in range(circ_center.shape[0]):
        dx, dy = circ_center[k, 0] - px0, circ_center[k, 1] - py0
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        nx = min(max(lx, x0), x1) - lx
        ny = min(max(ly, y0), y1) - ly
        if nx * nx + ny * ny < circ_radius[k] * circ_radius[k]:
            return True
    return False


def _compile_box():
    if os.environ.get("ROSSHAUN_SIM_NO_NUMBA"):
        return None
    try:
        import numba
    except ImportError:
        return None
    return numba.njit(cache=True, nogil=True)(_box_loops)


def box_overlaps_numpy(geometry, pose: Pose2D, x0: float, x1: float, y0: float, y1: float) -> bool:
    """Numpy version of :func:`box_overlaps` (used without numba)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    if len(geometry.seg_a):
        # segment endpoints into the box frame, then Liang-Barsky clipping against the box
        ax = geometry.seg_a[:, 0] - pose.x
        ay = geometry.seg_a[:, 1] - pose.y
        bx = geometry.seg_b[:, 0] - pose.x
        by = geometry.seg_b[:, 1] - pose.y
        px, py = c * ax + s * ay, -s * ax + c * ay
        qx, qy = c * bx + s * by, -s * bx + c * by
        tmin = np.zeros(len(px))
        tmax = np.ones(len(px))
        inside = np.ones(len(px), dtype=bool)
        for p, q, lo, hi in ((px, qx, x0, x1), (py, qy, y0, y1)):
            d = q - p
            flat = np.abs(d) < 1e-12
            inside &= ~(flat & ((p < lo) | (p > hi)))
            with np.errstate(divide="ignore", invalid="ignore"):
                t1 = np.where(flat, -np.inf, (lo - p) / d)
                t2 = np.where(flat, np.inf, (hi - p) / d)
            tmin = np.maximum(tmin, np.minimum(t1, t2))
            tmax = np.minimum(tmax, np.maximum(t1, t2))
        if np.any(inside & (tmin <= tmax)):
            return True
    if len(geometry.circ_center):
        dx = geometry.circ_center[:, 0] - pose.x
        dy = geometry.circ_center[:, 1] - pose.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        nx = np.clip(lx, x0, x1) - lx
        ny = np.clip(ly, y0, y1) - ly
        if np.any(nx * nx + ny * ny < geometry.circ_radius ** 2):
            return True
    return False


_box_kernel = _compile_box()


class Robot:
    """The simulated robot. Create with dimensions (``load_dimensions()``), a world's geometry,
    a start pose, a :class:`RobotNoise` and a numpy Generator; then call :meth:`step`.

    Attributes read by the rest of the sim (units SI):
      ``pose`` (Pose2D, base_link in map), ``v``, ``omega`` (true body twist [m/s], [rad/s]),
      ``wheel_speed`` (true wheel angular velocities (left, right) [rad/s]),
      ``wheel_angle`` (true cumulative wheel rotation (left, right) [rad]),
      ``commanded`` (commanded wheel speeds [rad/s]), ``issued_steps`` (float microsteps issued per
      wheel, what the step-counting ISR sees), ``bumper_closed``, ``blocked`` (last move cut by a
      collision), ``wheel_radius`` (true radii (left, right) [m]), ``wetness`` (0..1).
    """

    def __init__(self, dims, geometry, start: Pose2D, noise: RobotNoise = RobotNoise(), rng=None,
                 wetness: float = 0.0, climb_height: float = 0.03):
        noise.validate()
        self.dims = dims
        self.noise = noise
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.wetness = float(wetness)
        d = dims.drive
        if noise.radius_error is not None:
            err = np.asarray(noise.radius_error, dtype=float)
        else:
            err = self.rng.uniform(-noise.radius_tolerance, noise.radius_tolerance, 2)
        self.wheel_radius = tuple(float(r) for r in d.wheel_radius * (1.0 + err))
        self.steps_per_radian = d.steps_per_wheel_rev / (2.0 * math.pi)
        ch = dims.chassis
        half_width = max(ch.width / 2.0, (d.wheel_separation + d.wheel_width) / 2.0, dims.bumper.width / 2.0)
        self.footprint = (ch.x - ch.length / 2.0, max(ch.x + ch.length / 2.0, dims.bumper.x), -half_width, half_width)
        bw = dims.bumper.width / 2.0
        self.bumper_box = (dims.bumper.x - 0.02, dims.bumper.x + 0.003, -bw, bw)
        self._collide_all = geometry.taller_than(climb_height)
        self._bump_all = geometry.taller_than(dims.bumper.height_above_ground)
        # broad phase: only obstacles within _near_radius of _near_center are tested per step
        self._reach = math.hypot(max(abs(self.footprint[0]), abs(self.footprint[1])), half_width)
        self._near_radius = self._reach + 1.0
        self._near_center = None
        self.pose = start
        self.v = 0.0
        self.omega = 0.0
        self.commanded = (0.0, 0.0)
        # per-wheel state as [left, right] floats (cheaper than numpy for two numbers); the
        # properties below hand out arrays
        self._wheel_speed = [0.0, 0.0]
        self._wheel_angle = [0.0, 0.0]
        self._issued = [0.0, 0.0]
        self._lost = [0.0, 0.0]
        self._slip_noise = (0.0, 0.0)
        self._turn_noise = 0.0
        self.blocked = False
        self.bumper_closed = self.bumper_touching(start)

    @property
    def wheel_speed(self) -> np.ndarray:
        return np.array(self._wheel_speed)

    @property
    def wheel_angle(self) -> np.ndarray:
        return np.array(self._wheel_angle)

    @property
    def issued_steps(self) -> np.ndarray:
        return np.array(self._issued)

    @property
    def lost_steps(self) -> np.ndarray:
        return np.array(self._lost)

    def set_wheel_speeds(self, left: float, right: float):
        """Command wheel angular velocities [rad/s], clipped to the steppers' max_wheel_speed."""
        m = self.dims.drive.max_wheel_speed
        self.commanded = (min(max(float(left), -m), m), min(max(float(right), -m), m))

    def _refresh_near(self, pose: Pose2D):
        c = self._near_center
        if c is not None and math.hypot(pose.x - c[0], pose.y - c[1]) < 0.1:
            return
        self._near_center = (pose.x, pose.y)
        self._collide, self._collide_clear = self._collide_all.near(pose.x, pose.y, self._near_radius)
        self._bump, self._bump_clear = self._bump_all.near(pose.x, pose.y, self._near_radius)

    def _clear(self, pose: Pose2D, clearance: float) -> bool:
        """True when no obstacle can touch the robot: all are farther from the broad-phase
        centre than the robot's reach plus its distance from that centre."""
        c = self._near_center
        return math.hypot(pose.x - c[0], pose.y - c[1]) + self._reach < clearance

    def collides(self, pose: Pose2D) -> bool:
        self._refresh_near(pose)
        if self._clear(pose, self._collide_clear):
            return False
        return box_overlaps(self._collide, pose, *self.footprint)

    def bumper_touching(self, pose: Pose2D) -> bool:
        self._refresh_near(pose)
        if self._clear(pose, self._bump_clear):
            return False
        return box_overlaps(self._bump, pose, *self.bumper_box)

    def step(self, dt: float):
        """Advance the physics by ``dt`` seconds (keep dt <= 0.02 s so collisions are not tunnelled)."""
        n = self.noise
        cl, cr = self.commanded
        wl, wr = self._wheel_speed
        max_dw = n.max_wheel_accel * dt
        wl += min(max(cl - wl, -max_dw), max_dw)
        wr += min(max(cr - wr, -max_dw), max_dw)
        k_steps = dt * self.steps_per_radian
        self._issued[0] += cl * k_steps
        self._issued[1] += cr * k_steps
        self._lost[0] += (cl - wl) * k_steps
        self._lost[1] += (cr - wr) * k_steps
        self._wheel_speed = (wl, wr)
        self._wheel_angle[0] += wl * dt
        self._wheel_angle[1] += wr * dt

        if n.slip_noise > 0 or n.turn_slip_noise > 0:
            a = math.exp(-dt / n.slip_noise_tau)
            k = math.sqrt(1.0 - a * a)
            z = self.rng.standard_normal(3)
            ks = k * n.slip_noise * (1.0 + self.wetness)
            self._slip_noise = (a * self._slip_noise[0] + ks * z[0], a * self._slip_noise[1] + ks * z[1])
            self._turn_noise = a * self._turn_noise + k * n.turn_slip_noise * z[2]
        slip = n.slip_dry + n.slip_wet * self.wetness
        gl = wl * self.wheel_radius[0] * (1.0 - slip - self._slip_noise[0])
        gr = wr * self.wheel_radius[1] * (1.0 - slip - self._slip_noise[1])
        v = 0.5 * (gl + gr)
        turn_loss = n.turn_slip_dry + n.turn_slip_wet * self.wetness + self._turn_noise
        omega = (gr - gl) / self.dims.drive.wheel_separation * (1.0 - turn_loss)

        new = _advance(self.pose, v, omega, dt)
        self.blocked = False
        if self.collides(new):
            self.blocked = True
            lo, hi = 0.0, 1.0
            for _ in range(8):
                mid = 0.5 * (lo + hi)
                if self.collides(_advance(self.pose, v, omega, dt * mid)):
                    hi = mid
                else:
                    lo = mid
            new = _advance(self.pose, v, omega, dt * lo)
            v, omega = v * lo, omega * lo
        self.pose = new
        self.v, self.omega = v, omega
        self.bumper_closed = self.bumper_touching(new)


def _advance(p: Pose2D, v: float, omega: float, dt: float) -> Pose2D:
    """Exact integration of a constant twist over dt (arc of a circle)."""
    dth = omega * dt
    if abs(dth) < 1e-9:
        dx, dy = v * dt * math.cos(p.yaw + 0.5 * dth), v * dt * math.sin(p.yaw + 0.5 * dth)
    else:
        r = v / omega
        dx = r * (math.sin(p.yaw + dth) - math.sin(p.yaw))
        dy = -r * (math.cos(p.yaw + dth) - math.cos(p.yaw))
    yaw = math.atan2(math.sin(p.yaw + dth), math.cos(p.yaw + dth))
    return Pose2D(p.x + dx, p.y + dy, yaw)


def integrate_steps(pose: Pose2D, d_left_steps: float, d_right_steps: float, dims) -> Pose2D:
    """Dead reckoning from step-count increments with the nominal dimensions (what the
    interface node's odometry does); used by the fidelity tests."""
    d = dims.drive
    sl = d_left_steps * d.metres_per_step
    sr = d_right_steps * d.metres_per_step
    ds = 0.5 * (sl + sr)
    dth = (sr - sl) / d.wheel_separation
    return _advance(pose, ds, dth, 1.0)
