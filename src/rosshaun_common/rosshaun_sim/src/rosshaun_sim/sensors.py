"""Sensor physics, as the device emulators call it. SI units; ranges in metres, 0 = no return.

* :class:`SharpIR` - Sharp GP2Y0A710K0F on the 3sd turret: true range -> output voltage through
  the thesis's calibrated curve ``V = 163.994036 / L_cm + 1.000759`` (SPEC 4.2.2), a small
  short-reading bias (the thesis measured -1..-2 %), voltage noise growing with sunlight, the
  fold-over below 0.4 m (the voltage falls again, so a close object reads as a far one), no
  return beyond 5.5 m, from glass, from mirrors, or at grazing incidence.
* :class:`Ultrasonic` - a cone of rays; the nearest valid echo in the cone wins. Smooth surfaces
  reflect specularly: an echo returns only while the surface normal is within
  ``max_incidence`` of the cone axis (the thesis: objects turned 30 deg are missed); foliage,
  bark and fabric scatter and always return. Dropouts, range noise, false echoes off droplets in
  humid air, ground echoes over grass. Used for the turret's two sensors (15 deg) and the four
  SRF02 on the front bar.
* :class:`ImuModel` - Razor 9DOF: gyro with noise and random-walk bias, accelerometer, the
  on-board DCM yaw with slow drift and (switchable) the thesis's yaw jumps while the motors run.
* :class:`LidarLite` - the proposed upgrade: 40 m, 1 cm resolution, +/-2.5 cm noise.
* :class:`Gnss` - the proposed RTK-GNSS: fixed / float / no fix with noise and Markov outages.

:class:`SensorSuite` binds them to a :class:`~rosshaun_sim.simulation.Simulation` (``sim.sensors``)
and places them on the robot with the dimensions of rosshaun_description.
"""
import math
import os
from dataclasses import dataclass, field
from typing import Dict, NamedTuple, Optional, Tuple

import numpy as np

from .raycast import RayHits, angle_to_normal, cast_rays, cone_angles
from .world import SURFACE_INDEX

GRAVITY = 9.80665


def _surface_table(names):
    """Boolean lookup by surface index; the extra last entry answers NO_HIT (-1)."""
    table = np.zeros(len(SURFACE_INDEX) + 1, dtype=bool)
    table[[SURFACE_INDEX[n] for n in names]] = True
    return table


_IR_SEES = ~_surface_table(["glass", "mirror"])
_IR_SEES[-1] = False
_DIFFUSE = _surface_table(["foliage", "bark", "fabric"])


# ----------------------------------------------------------------------------------- Sharp IR

@dataclass(frozen=True)
class SharpConfig:
    curve_a: float = 1.63994036     # V*m: V = a / L + b (thesis: 163.994036 V*cm)
    curve_b: float = 1.000759       # V
    fold_range: float = 0.4         # below this the output falls again (fold-over) [m]
    max_range: float = 5.5          # no return beyond [m]
    output_max: float = 3.3         # the sensor's output swing [V]
    no_return_voltage: float = 0.9  # output with nothing in range (below curve_b: no valid distance) [V]
    range_bias: float = -0.015      # relative reading error (thesis: -1..-2 % up to 4.8 m)
    noise: float = 0.006            # voltage noise std [V]
    sun_noise: float = 0.05         # extra voltage noise std at full sun, outdoors [V]
    max_incidence: float = math.radians(75.0)   # no return at more grazing incidence [rad]
    invalid_above: float = 3.0      # voltages above this give no distance (thesis) [V]


class SharpIR:
    def __init__(self, config: SharpConfig = SharpConfig()):
        self.config = config

    def curve(self, ranges) -> np.ndarray:
        """Noise-free output voltage for true ranges [m] (no return handling)."""
        c = self.config
        r = np.maximum(np.asarray(ranges, dtype=float), 1e-6)
        v_fold = c.curve_a / c.fold_range + c.curve_b
        v = np.where(r >= c.fold_range, c.curve_a / r + c.curve_b, v_fold * r / c.fold_range)
        return np.minimum(v, c.output_max)

    def voltage(self, hits, sun: float, rng) -> np.ndarray:
        """Output voltage [V] for :class:`~rosshaun_sim.raycast.RayHits` of the IR beam."""
        return self._voltage(hits.ranges, hits.surface, hits.incidence, sun, rng.standard_normal(len(hits.ranges)))

    def _voltage(self, ranges, surface, incidence, sun, z):
        c = self.config
        # comparisons with nan / inf (no hit) are False: no return
        seen = _IR_SEES[surface] & (ranges <= c.max_range) & (incidence <= c.max_incidence)
        v = np.where(seen, self.curve(np.where(seen, ranges, 1.0) * (1.0 + c.range_bias)), c.no_return_voltage)
        v = v + z * math.hypot(c.noise, c.sun_noise * sun)
        return np.minimum(np.maximum(v, 0.0), c.output_max)

    def measure(self, ranges, surface, incidence, sun: float, rng):
        """(voltage [V], the firmware's distance [m], 0 = none) for true ray hits, in one pass
        (compiled when numba is available; same results as :meth:`voltage` + :meth:`distance`)."""
        z = rng.standard_normal(len(ranges))
        if _sharp_kernel is None:
            v = self._voltage(ranges, surface, incidence, sun, z)
            return v, self.distance(v)
        c = self.config
        v, d = np.empty(len(ranges)), np.empty(len(ranges))
        _sharp_kernel(ranges, surface, incidence, z, _IR_SEES, c.curve_a, c.curve_b, c.fold_range, c.max_range,
                      c.output_max, c.no_return_voltage, c.range_bias, math.hypot(c.noise, c.sun_noise * sun),
                      c.max_incidence, c.invalid_above, v, d)
        return v, d

    def distance(self, voltage) -> np.ndarray:
        """The firmware's conversion: L = a / (V - b) [m]; 0 where V is above ``invalid_above``,
        at or below the voltage of ``max_range``, i.e. where the curve gives no distance."""
        c = self.config
        v = np.asarray(voltage, dtype=float)
        v_min = c.curve_a / c.max_range + c.curve_b
        ok = (v <= c.invalid_above) & (v >= v_min)
        return np.where(ok, c.curve_a / np.maximum(v - c.curve_b, 1e-9), 0.0)


def _sharp_loops(ranges, surface, incidence, z, ir_sees, a, b, fold, max_range, output_max, no_return,
                 bias, sigma, max_incidence, invalid_above, v_out, d_out):
    """SharpIR._voltage followed by SharpIR.distance as loops, for numba; fills v_out, d_out."""
    v_fold = a / fold + b
    v_min = a / max_range + b
    for i in range(ranges.shape[0]):
        r = ranges[i]
        if ir_sees[surface[i]] and r <= max_range and incidence[i] <= max_incidence:
            rb = max(r * (1.0 + bias), 1e-6)
            v = a / rb + b if rb >= fold else v_fold * rb / fold
            v = min(v, output_max)
        else:
            v = no_return
        v = min(max(v + z[i] * sigma, 0.0), output_max)
        v_out[i] = v
        d_out[i] = a / max(v - b, 1e-9) if (v <= invalid_above and v >= v_min) else 0.0


# --------------------------------------------------------------------------------- ultrasonic

@dataclass(frozen=True)
class UltrasonicConfig:
    opening: float = math.radians(15.0)    # full cone opening [rad]
    rays: int = 7                          # rays sampled across the cone
    min_range: float = 0.02                # [m]
    max_range: float = 4.0                 # [m]
    max_incidence: float = math.radians(30.0)   # specular surfaces: max angle of the normal to the cone axis [rad]
    noise: float = 0.01                    # range noise std [m] ...
    noise_relative: float = 0.01           # ... plus this fraction of the range
    dropout: float = 0.02                  # probability of no echo at all
    false_echo_rate: float = 0.15          # probability of an echo off droplets at humidity 1
    false_echo_max: float = 1.0            # droplet echoes come from up to this range [m]
    ground_echo_range: float = 1.2         # outdoors, grass echoes from beyond about this range [m]
    ground_echo_prob: float = 0.3          # probability of a grass echo when nothing nearer answers


def srf02_config(dims) -> UltrasonicConfig:
    """SRF02 front bar sensors with the cone and range limits of robot.yaml."""
    s = dims.srf02
    return UltrasonicConfig(opening=s.field_of_view, rays=9, min_range=s.min_range, max_range=s.max_range,
                            ground_echo_range=2.0, ground_echo_prob=0.1)


class Ultrasonic:
    def __init__(self, config: UltrasonicConfig = UltrasonicConfig()):
        self.config = config
        self._offsets = cone_angles(0.0, config.opening, config.rays)[None, :]

    def measure(self, geometry, origin, axis: float, height: float, humidity: float, outdoor: bool,
                rng) -> float:
        """One ping from ``origin`` (x, y) along map heading ``axis`` at ``height`` [m]: range [m], 0 = no echo."""
        return float(self.measure_many(geometry, np.asarray(origin, dtype=float)[None, :], np.array([axis]),
                                       height, humidity, outdoor, rng)[0])

    def cone_rays(self, origins, axes):
        """(ray origins (S*rays, 2), ray headings (S*rays,)) sampling the cones of S sensors."""
        angles = (np.asarray(axes, dtype=float)[:, None] + self._offsets).ravel()
        return np.repeat(origins, self.config.rays, axis=0), angles

    def measure_many(self, geometry, origins, axes, height: float, humidity: float, outdoor: bool,
                     rng) -> np.ndarray:
        """Pings of several sensors at once: ``origins`` (S, 2), ``axes`` (S,). Returns (S,) ranges, 0 = no echo."""
        ray_origins, angles = self.cone_rays(origins, axes)
        hits = cast_rays(geometry, ray_origins, angles, self.config.max_range, height)
        return self.from_hits(hits, geometry, origins, axes, height, humidity, outdoor, rng)

    def from_hits(self, hits, geometry, origins, axes, height: float, humidity: float, outdoor: bool,
                  rng) -> np.ndarray:
        """Ranges of S sensors from the ray hits of their :meth:`cone_rays` (lets a caller cast
        these rays together with others in one call)."""
        c = self.config
        axes = np.asarray(axes, dtype=float)
        s = len(axes)
        g = geometry.taller_than(height)
        u = rng.random((5, s))
        z = rng.standard_normal(s)
        args = (hits.ranges, hits.surface, hits.normal, np.ascontiguousarray(origins, dtype=float), axes, c.rays,
                g.circ_center, g.circ_radius, _DIFFUSE, c.max_incidence, c.opening, c.min_range, c.max_range,
                bool(outdoor), c.ground_echo_range, c.ground_echo_prob, c.false_echo_rate * humidity,
                c.false_echo_max, c.noise, c.noise_relative, c.dropout, u, z)
        if _echo_kernel is None:
            return _echo_numpy(*args)
        out = np.empty(s)  # allocated here: compiled functions returning arrays cost a dtype unpickle each
        _echo_kernel(*args, out)
        return out


def _echo_numpy(ray_r, ray_surface, ray_normal, origins, axes, rays, circ_center, circ_radius, diffuse,
                max_incidence, opening, min_range, max_range, outdoor, ground_range, ground_prob,
                false_prob, false_max, noise, noise_relative, dropout, u, z):
    """Nearest valid echo per cone, then ground echoes, droplet echoes, noise and dropouts.
    ``u`` (5, S) uniforms and ``z`` (S,) normals are drawn by the caller."""
    s = len(axes)
    with np.errstate(invalid="ignore", divide="ignore"):
        # a specular surface answers only while its normal at the hit is within max_incidence
        # of the cone axis (sound hitting it more obliquely is reflected away from the sensor)
        axis_inc = angle_to_normal(np.repeat(axes, rays), ray_normal).reshape(s, rays)
        valid = (ray_surface >= 0).reshape(s, rays) & (diffuse[ray_surface].reshape(s, rays) | (axis_inc <= max_incidence))
        ranges = np.where(valid, ray_r.reshape(s, rays), np.inf).min(axis=1)
        if len(circ_center):
            # posts, trunks, table legs can be too thin to be caught between sampled rays: a
            # round object returns its nearest point once any part of it is in the cone
            dx = circ_center[:, 0] - origins[:, 0:1]
            dy = circ_center[:, 1] - origins[:, 1:2]
            dist = np.hypot(dx, dy)
            off = np.abs((np.arctan2(dy, dx) - axes[:, None] + math.pi) % (2 * math.pi) - math.pi)
            half_width = np.arcsin(np.minimum(circ_radius / dist, 1.0))
            surface_r = np.maximum(dist - circ_radius, 0.0)
            inside = (off - half_width <= 0.5 * opening) & (surface_r <= max_range)
            ranges = np.minimum(ranges, np.where(inside, surface_r, np.inf).min(axis=1))
        ranges = np.maximum(ranges, min_range)
        if outdoor:
            ground_r = ground_range - 0.3 * np.log(1.0 - u[0])   # exponential tail beyond
            ranges = np.where((u[1] < ground_prob) & (ground_r < ranges) & (ground_r <= max_range), ground_r, ranges)
        false_r = min_range + u[2] * (false_max - min_range)
        ranges = np.where((u[3] < false_prob) & (false_r < ranges), false_r, ranges)
        finite = ranges < np.inf
        ranges = ranges + z * (noise + noise_relative * np.where(finite, ranges, 0.0))
        ok = finite & (u[4] >= dropout) & (ranges <= max_range)
        return np.where(ok, np.maximum(ranges, min_range), 0.0)


def _echo_loops(ray_r, ray_surface, ray_normal, origins, axes, rays, circ_center, circ_radius, diffuse,
                max_incidence, opening, min_range, max_range, outdoor, ground_range, ground_prob,
                false_prob, false_max, noise, noise_relative, dropout, u, z, out):
    """The same as :func:`_echo_numpy` as loops, for numba; fills ``out`` in place."""
    s = axes.shape[0]
    for i in range(s):
        out[i] = 0.0
        best = np.inf
        for k in range(rays):
            j = i * rays + k
            surf = ray_surface[j]
            if surf < 0:
                continue
            inc = math.acos(min(abs(math.cos(ray_normal[j] - axes[i])), 1.0))
            if (diffuse[surf] or inc <= max_incidence) and ray_r[j] < best:
                best = ray_r[j]
        for k in range(circ_center.shape[0]):
            dx = circ_center[k, 0] - origins[i, 0]
            dy = circ_center[k, 1] - origins[i, 1]
            dist = math.hypot(dx, dy)
            off = abs((math.atan2(dy, dx) - axes[i] + math.pi) % (2 * math.pi) - math.pi)
            half_width = math.asin(min(circ_radius[k] / dist, 1.0)) if dist > 0 else math.pi
            surface_r = max(dist - circ_radius[k], 0.0)
            if off - half_width <= 0.5 * opening and surface_r <= max_range and surface_r < best:
                best = surface_r
        best = max(best, min_range)
        if outdoor:
            ground_r = ground_range - 0.3 * math.log(1.0 - u[0, i])
            if u[1, i] < ground_prob and ground_r < best and ground_r <= max_range:
                best = ground_r
        false_r = min_range + u[2, i] * (false_max - min_range)
        if u[3, i] < false_prob and false_r < best:
            best = false_r
        if best < np.inf:
            best = best + z[i] * (noise + noise_relative * best)
            if u[4, i] >= dropout and best <= max_range:
                out[i] = max(best, min_range)


def _jit(function):
    """``function`` compiled with numba, or None without numba (or with ROSSHAUN_SIM_NO_NUMBA set)."""
    if os.environ.get("ROSSHAUN_SIM_NO_NUMBA"):
        return None
    try:
        import numba
    except ImportError:
        return None
    return numba.njit(cache=True, nogil=True)(function)


_echo_kernel = _jit(_echo_loops)
_sharp_kernel = _jit(_sharp_loops)


# ---------------------------------------------------------------------------------------- IMU

@dataclass(frozen=True)
class ImuConfig:
    gyro_noise: float = 0.003            # gyro white noise std per sample [rad/s]
    gyro_bias_std: float = 0.004         # initial gyro bias std [rad/s]
    gyro_bias_walk: float = 0.0004       # gyro bias random walk [rad/s/sqrt(s)]
    accel_noise: float = 0.05            # accelerometer noise std [m/s^2]
    yaw_drift_tau: float = 60.0          # the DCM's magnetometer pulls the yaw error back with this time constant [s]
    yaw_jumps: bool = False              # the thesis's yaw jumps while the motors are powered
    yaw_jump_rate: float = 0.05          # jumps per second while the wheels turn
    yaw_jump_std: float = 0.6            # size of a jump [rad]


class ImuReading(NamedTuple):
    yaw: float                 # on-board DCM orientation [rad] (REP 103: yaw about z, ccw)
    pitch: float
    roll: float
    gyro: Tuple[float, float, float]      # angular velocity in the IMU frame [rad/s]
    accel: Tuple[float, float, float]     # specific force in the IMU frame [m/s^2] (+g on z at rest)


class ImuModel:
    def __init__(self, config: ImuConfig, rng):
        self.config = config
        self.rng = rng
        self.gyro_bias = rng.normal(0.0, config.gyro_bias_std, 3)
        self.yaw_error = 0.0
        self._last_v = 0.0
        self._accel_x = 0.0
        self._v = 0.0
        self._omega = 0.0

    def step(self, dt: float, v: float, omega: float, motors_on: bool):
        c = self.config
        self.gyro_bias = self.gyro_bias + self.rng.normal(0.0, c.gyro_bias_walk * math.sqrt(dt), 3)
        self.yaw_error += self.gyro_bias[2] * dt - self.yaw_error * dt / c.yaw_drift_tau
        if c.yaw_jumps and motors_on and self.rng.random() < c.yaw_jump_rate * dt:
            self.yaw_error += self.rng.normal(0.0, c.yaw_jump_std)
        self._accel_x = (v - self._last_v) / dt
        self._last_v = v
        self._omega, self._v = omega, v

    def reading(self, true_yaw: float) -> ImuReading:
        c, r = self.config, self.rng
        yaw = true_yaw + self.yaw_error
        gyro = np.array([0.0, 0.0, self._omega]) + self.gyro_bias + r.normal(0.0, c.gyro_noise, 3)
        accel = np.array([self._accel_x, self._v * self._omega, GRAVITY])
        accel = accel + r.normal(0.0, c.accel_noise, 3)
        return ImuReading(math.atan2(math.sin(yaw), math.cos(yaw)), 0.0, 0.0, tuple(gyro), tuple(accel))


# ------------------------------------------------------------------------------ LIDAR-Lite v3

@dataclass(frozen=True)
class LidarLiteConfig:
    max_range: float = 40.0        # [m]
    min_range: float = 0.05        # [m]
    noise: float = 0.025           # range noise std [m] (datasheet +/-2.5 cm)
    resolution: float = 0.01       # [m]
    max_incidence: float = math.radians(80.0)


class LidarLite:
    def __init__(self, config: LidarLiteConfig = LidarLiteConfig()):
        self.config = config

    def ranges(self, geometry, origin, angles, height: float, rng) -> np.ndarray:
        """Ranges [m] along map headings ``angles``; 0 = no return (mirrors, out of range).
        The laser passes through glass."""
        c = self.config
        hits = cast_rays(geometry, origin, angles, c.max_range, height, skip_surfaces=[SURFACE_INDEX["glass"]])
        ok = hits.hit & (hits.surface != SURFACE_INDEX["mirror"])
        ok &= np.nan_to_num(hits.incidence, nan=math.pi) <= c.max_incidence
        r = hits.ranges + rng.normal(0.0, c.noise, len(hits.ranges))
        r = np.round(r / c.resolution) * c.resolution
        return np.where(ok & (r >= c.min_range), np.minimum(r, c.max_range), 0.0)


# ------------------------------------------------------------------------------------ RTK GNSS

@dataclass(frozen=True)
class GnssConfig:
    fixed_std: float = 0.02          # horizontal std with an RTK fixed solution [m]
    float_std: float = 0.4           # horizontal std with a float solution [m]
    mean_fixed_time: float = 120.0   # mean time in RTK fixed before degrading [s]
    mean_float_time: float = 20.0    # mean time in float before recovering or losing the fix [s]
    mean_outage_time: float = 10.0   # mean duration of an outage [s]


class GnssFix(NamedTuple):
    status: str            # "rtk_fixed", "float" or "no_fix"
    x: float               # map frame [m] (nan without fix)
    y: float
    latitude: float        # WGS84 [deg] (nan without fix or without a world datum)
    longitude: float
    std: float             # horizontal standard deviation [m] (nan without fix)


class Gnss:
    STATES = ("rtk_fixed", "float", "no_fix")

    def __init__(self, config: GnssConfig, rng, datum: Optional[Tuple[float, float]]):
        self.config = config
        self.rng = rng
        self.datum = datum
        self.status = "rtk_fixed"

    def step(self, dt: float):
        c, r = self.config, self.rng
        if self.status == "rtk_fixed":
            if r.random() < dt / c.mean_fixed_time:
                self.status = "float" if r.random() < 0.6 else "no_fix"
        elif self.status == "float":
            if r.random() < dt / c.mean_float_time:
                self.status = "rtk_fixed" if r.random() < 0.7 else "no_fix"
        elif r.random() < dt / c.mean_outage_time:
            self.status = "float"

    def fix(self, x: float, y: float) -> GnssFix:
        if self.status == "no_fix":
            return GnssFix("no_fix", math.nan, math.nan, math.nan, math.nan, math.nan)
        std = self.config.fixed_std if self.status == "rtk_fixed" else self.config.float_std
        fx, fy = x + self.rng.normal(0.0, std), y + self.rng.normal(0.0, std)
        lat = lon = math.nan
        if self.datum is not None:
            earth = 6378137.0
            lat = self.datum[0] + math.degrees(fy / earth)
            lon = self.datum[1] + math.degrees(fx / (earth * math.cos(math.radians(self.datum[0]))))
        return GnssFix(self.status, fx, fy, lat, lon, std)


# ----------------------------------------------------------------------------------- the suite

@dataclass(frozen=True)
class SensorConfig:
    sharp: SharpConfig = field(default_factory=SharpConfig)
    turret_ultrasonic: UltrasonicConfig = field(default_factory=UltrasonicConfig)
    srf02: Optional[UltrasonicConfig] = None     # None: from robot.yaml (srf02_config)
    imu: ImuConfig = field(default_factory=ImuConfig)
    lidar_lite: LidarLiteConfig = field(default_factory=LidarLiteConfig)
    gnss: GnssConfig = field(default_factory=GnssConfig)


class TurretSample(NamedTuple):
    ir_voltage: float      # Sharp output [V]
    ir_range: float        # the thesis's conversion of that voltage [m], 0 = no distance
    us_left: float         # left ultrasonic (+22 deg) [m], 0 = no echo
    us_right: float        # right ultrasonic (-22 deg) [m], 0 = no echo


class SensorSuite:
    """All sensors of one simulation, placed with robot.yaml. Turret angles are in laser_link
    (0 = straight ahead, positive = left), in radians."""

    def __init__(self, sim, config: SensorConfig = SensorConfig()):
        self.sim = sim
        self.configure(config)

    def configure(self, config: SensorConfig):
        sim = self.sim
        self.config = config
        self.sharp = SharpIR(config.sharp)
        self.turret_ultrasonic = Ultrasonic(config.turret_ultrasonic)
        self.srf02 = Ultrasonic(config.srf02 or srf02_config(sim.dims))
        self.imu = ImuModel(config.imu, sim.rng)
        self.lidar_lite = LidarLite(config.lidar_lite)
        self.gnss = Gnss(config.gnss, sim.rng, sim.world.datum)
        names = list(sim.dims.srf02.sensors)
        self.srf02_names = names
        self._srf_xy = np.array([[sim.dims.srf02.sensors[n].x, sim.dims.srf02.sensors[n].y] for n in names])
        self._srf_yaw = np.array([sim.dims.srf02.sensors[n].yaw for n in names])

    def step(self, dt: float):
        r = self.sim.robot
        self.imu.step(dt, r.v, r.omega, r.commanded != (0.0, 0.0))
        self.gnss.step(dt)

    def _to_map(self, bx: float, by: float):
        p = self.sim.robot.pose
        c, s = math.cos(p.yaw), math.sin(p.yaw)
        return p.x + c * bx - s * by, p.y + s * bx + c * by

    def turret_origin(self):
        """(x, y) of the turret axis in the map frame [m]."""
        t = self.sim.dims.turret
        return self._to_map(t.x, t.y)

    def ir_voltage(self, turret_angle: float) -> float:
        sim, t = self.sim, self.sim.dims.turret
        hits = cast_rays(sim.world.geometry, self.turret_origin(), [sim.robot.pose.yaw + turret_angle],
                         self.sharp.config.max_range * 1.5, t.height_above_ground)
        return float(self.sharp.voltage(hits, self._sun(), sim.rng)[0])

    def turret_ultrasonic_ranges(self, turret_angle: float):
        """(left, right) ranges [m] of the turret's two ultrasonic sensors, 0 = no echo."""
        sim, t = self.sim, self.sim.dims.turret
        yaw = sim.robot.pose.yaw + turret_angle
        o = np.array(self.turret_origin())
        env = sim.world.environment
        r = self.turret_ultrasonic.measure_many(sim.world.geometry, np.vstack([o, o]),
                                                np.array([yaw + t.ultrasonic_offset, yaw - t.ultrasonic_offset]),
                                                t.height_above_ground, env.humidity, env.outdoor, sim.rng)
        return float(r[0]), float(r[1])

    def turret_sample(self, turret_angle: float) -> TurretSample:
        """What the Nano measures at one turret position: IR voltage and both ultrasonic ranges."""
        v, ir, left, right = self.turret_samples([turret_angle])
        return TurretSample(float(v[0]), float(ir[0]), float(left[0]), float(right[0]))

    def turret_samples(self, turret_angles):
        """Vectorised :meth:`turret_sample` for several turret angles at the current pose (one
        ray cast for all IR beams, one for all ultrasonic cones). Returns four arrays:
        (ir_voltage [V], ir_range [m], us_left [m], us_right [m]); 0 range = no return."""
        sim, t = self.sim, self.sim.dims.turret
        yaw = sim.robot.pose.yaw + np.asarray(turret_angles, dtype=float)
        o = np.array(self.turret_origin())
        env = sim.world.environment
        n = len(yaw)
        axes = np.concatenate([yaw + t.ultrasonic_offset, yaw - t.ultrasonic_offset])
        us_angles = (axes[:, None] + self.turret_ultrasonic._offsets).ravel()
        # one cast from the turret for the IR beams and all ultrasonic sub-rays; each sensor
        # applies its own range limit
        reach = max(self.sharp.config.max_range * 1.5, self.turret_ultrasonic.config.max_range)
        hits = cast_rays(sim.world.geometry, o, np.concatenate([yaw, us_angles]), reach, t.height_above_ground)
        v, d = self.sharp.measure(hits.ranges[:n], hits.surface[:n], hits.incidence[:n], self._sun(), sim.rng)
        us_hits = RayHits(*(f[n:] for f in hits))
        us = self.turret_ultrasonic.from_hits(us_hits, sim.world.geometry, np.broadcast_to(o, (2 * n, 2)), axes,
                                              t.height_above_ground, env.humidity, env.outdoor, sim.rng)
        return v, d, us[:n], us[n:]

    def srf02_ranges(self, names=None) -> Dict[str, float]:
        """Ranges [m] of the SRF02 front sensors (all four, or ``names``), 0 = no echo."""
        sim = self.sim
        idx = [self.srf02_names.index(n) for n in (names or self.srf02_names)]
        p = sim.robot.pose
        c, s = math.cos(p.yaw), math.sin(p.yaw)
        xy = self._srf_xy[idx]
        origins = np.column_stack([p.x + c * xy[:, 0] - s * xy[:, 1], p.y + s * xy[:, 0] + c * xy[:, 1]])
        env = sim.world.environment
        r = self.srf02.measure_many(sim.world.geometry, origins, p.yaw + self._srf_yaw[idx],
                                    sim.dims.srf02.height_above_ground, env.humidity, env.outdoor, sim.rng)
        return {self.srf02_names[i]: float(v) for i, v in zip(idx, r)}

    def imu_reading(self) -> ImuReading:
        return self.imu.reading(self.sim.robot.pose.yaw)

    def lidar_lite_ranges(self, turret_angles) -> np.ndarray:
        """LIDAR-Lite v3 on the turret: ranges [m] at laser_link angles, 0 = no return."""
        sim, t = self.sim, self.sim.dims.turret
        return self.lidar_lite.ranges(sim.world.geometry, self.turret_origin(),
                                      sim.robot.pose.yaw + np.asarray(turret_angles, dtype=float),
                                      t.height_above_ground, sim.rng)

    def gnss_fix(self) -> GnssFix:
        p = self.sim.robot.pose
        return self.gnss.fix(p.x, p.y)

    def _sun(self) -> float:
        env = self.sim.world.environment
        return env.sun if env.outdoor else 0.0
