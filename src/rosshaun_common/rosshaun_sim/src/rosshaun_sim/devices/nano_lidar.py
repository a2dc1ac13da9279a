"""The emulated Nano of the 3sd scanner: the firmware's behaviour and bytes, on simulated time.

It does what ``firmware/nano_lidar/nano_lidar.ino`` does — homes, sweeps one 0.46875 deg step at
a time, reads the IR sensor and pings the left ultrasonic sensor on even steps and the right one
on odd steps, keeps a 64-entry ring buffer, answers requests with frames of at most 8 entries and
sleeps when the host stops asking — and speaks the wire protocol of
:mod:`three_sd_lidar.protocol` (imported, not copied).

Every measurement is taken at its own step time through :class:`TurretPhysics`, i.e. at the
robot's pose at that instant, so a scan smears while the robot turns, as on the real robot.
"""
import collections
import math
from dataclasses import dataclass
from typing import Deque, Dict, List, Protocol

import numpy as np

from three_sd_lidar.protocol import MAX_ENTRIES, REQUEST, Entry, Frame, FrameDecoder, encode_frame
from three_sd_lidar.sharp import SharpEquation

from rosshaun_description.dimensions import load_dimensions

from ..raycast import cast_rays
from . import SerialDevice, register_device


class TurretPhysics(Protocol):
    """What the emulator needs from the simulator, vectorised over the turret steps due since
    the last update: ``times`` (N,) sim times [s], ``bearings`` (N,) in laser_link [rad]."""

    def ir_ranges(self, times: np.ndarray, bearings: np.ndarray) -> np.ndarray:
        """The Sharp sensor's ranges [m] (0 = no reading), each at its own time."""

    def us_ranges(self, times: np.ndarray, bearings: np.ndarray) -> np.ndarray:
        """Ultrasonic ranges [m] (0 = no echo), each at its own time."""


class SimTurretPhysics:
    """:class:`TurretPhysics` on a :class:`~rosshaun_sim.simulation.Simulation`: the turret's
    pose at any instant between two physics steps is interpolated, so every reading is taken
    from where the robot was at that instant. The IR voltage goes through the firmware's Sharp
    equation (``equation``), as on the Nano."""

    def __init__(self, sim, equation: SharpEquation = SharpEquation()):
        self.sim = sim
        self.equation = equation
        self._previous = self._current = (sim.time, sim.robot.pose)
        sim.add_step_hook(self._record)

    def _record(self, sim):
        self._previous, self._current = self._current, (sim.time, sim.robot.pose)

    def turret_poses(self, times):
        """(origins (N, 2), yaws (N,)) of the turret axis in the map frame at ``times`` (within
        the last physics step)."""
        (t0, p0), (t1, p1) = self._previous, self._current
        times = np.asarray(times, dtype=float)
        f = np.zeros_like(times) if t1 <= t0 else np.clip((times - t0) / (t1 - t0), 0.0, 1.0)
        yaw = p0.yaw + f * math.remainder(p1.yaw - p0.yaw, 2.0 * math.pi)
        x, y = p0.x + f * (p1.x - p0.x), p0.y + f * (p1.y - p0.y)
        t = self.sim.dims.turret
        c, s = np.cos(yaw), np.sin(yaw)
        return np.column_stack([x + c * t.x - s * t.y, y + s * t.x + c * t.y]), yaw

    def ir_ranges(self, times, bearings):
        sim = self.sim
        origins, yaw = self.turret_poses(times)
        sharp = sim.sensors.sharp
        hits = cast_rays(sim.world.geometry, origins, yaw + np.asarray(bearings, dtype=float),
                         sharp.config.max_range * 1.5, sim.dims.turret.height_above_ground)
        env = sim.world.environment
        voltage = sharp.voltage(hits, env.sun if env.outdoor else 0.0, sim.rng)
        return np.asarray(self.equation.distance_cm(voltage)) / 100.0

    def us_ranges(self, times, bearings):
        sim = self.sim
        origins, yaw = self.turret_poses(times)
        env = sim.world.environment
        return sim.sensors.turret_ultrasonic.measure_many(
            sim.world.geometry, origins, yaw + np.asarray(bearings, dtype=float),
            sim.dims.turret.height_above_ground, env.humidity, env.outdoor, sim.rng)


@dataclass(frozen=True)
class NanoLidarConfig:
    sweep_period: float = 2.0          # one sweep plus the homing run back [s]
    homing_speedup: float = 4.0        # homing steps this much faster than sweep steps
    sweep_min: float = None            # angle of step 0 [rad]; default robot.yaml turret
    step_angle: float = None           # [rad]; default robot.yaml turret
    max_position: int = None           # MAX: last step; default from robot.yaml's sweep limits
    ultrasonic_offset: float = None    # [rad]; default robot.yaml turret
    ring_size: int = 64
    entries_per_frame: int = 8
    connection_timeout: float = 1.0    # no request for this long: sleep [s]
    echo_steps: int = 2                # an entry waits this many steps for its ping to end

    def resolved(self) -> "NanoLidarConfig":
        turret = load_dimensions().turret
        sweep_min = turret.sweep_min if self.sweep_min is None else self.sweep_min
        step = turret.step_angle if self.step_angle is None else self.step_angle
        max_position = (int(math.floor((turret.sweep_max - turret.sweep_min) / step + 1e-9))
                        if self.max_position is None else self.max_position)
        offset = turret.ultrasonic_offset if self.ultrasonic_offset is None else self.ultrasonic_offset
        if not 0 < self.entries_per_frame <= MAX_ENTRIES:
            raise ValueError(f"entries_per_frame must be 1..{MAX_ENTRIES}")
        if self.sweep_period <= 0 or self.homing_speedup <= 0:
            raise ValueError("sweep_period and homing_speedup must be positive")
        return NanoLidarConfig(self.sweep_period, self.homing_speedup, sweep_min, step, max_position,
                               offset, self.ring_size, self.entries_per_frame,
                               self.connection_timeout, self.echo_steps)

    @property
    def step_period(self) -> float:
        """Sweep steps (MAX + 1) plus as many homing steps at homing_speedup fill sweep_period."""
        steps = self.max_position + 1
        return self.sweep_period / (steps * (1.0 + 1.0 / self.homing_speedup))

    @property
    def homing_time(self) -> float:
        return (self.max_position + 1) * self.step_period / self.homing_speedup


@dataclass
class _Buffered:
    sweep: int
    position: int
    entry: Entry
    taken: float
    ready: float  # when it enters the ring (its echo window is over)


class NanoLidar:
    """Call :meth:`receive` with the bytes the host wrote and the sim time; it returns the
    bytes the Nano answers. Time only moves forward."""

    def __init__(self, physics: TurretPhysics, config: NanoLidarConfig = NanoLidarConfig(), start_time: float = 0.0):
        self.physics = physics
        self.config = config.resolved()
        self.sweep_number = 0
        self._time = start_time
        self._last_request = start_time
        self._sleeping = False
        self._pending: Deque[_Buffered] = collections.deque()   # measured, echo window open
        self._ring: Deque[_Buffered] = collections.deque(maxlen=self.config.ring_size)
        self._last_position = 0
        self._request_sync = False
        self._start_sweep(start_time + self.config.homing_time)

    # --- turret -------------------------------------------------------------------------------
    def _start_sweep(self, at: float):
        self._sweep_start = at   # time of step 0
        self._next_step = 0
        self._homing_until = None

    def turret_angle(self, step: int) -> float:
        return self.config.sweep_min + step * self.config.step_angle

    def _measure(self, steps, times):
        """Readings of the steps due since the last update, in one call per sensor kind."""
        if not steps:
            return
        steps = np.asarray(steps)
        times = np.asarray(times, dtype=float)
        angle = self.config.sweep_min + steps * self.config.step_angle
        even = steps % 2 == 0
        # The left sensor pings on even steps, the right one on odd steps (as the firmware).
        us_bearing = np.where(even, angle + self.config.ultrasonic_offset, angle - self.config.ultrasonic_offset)
        ir = self.physics.ir_ranges(times, angle)
        us = self.physics.us_ranges(times, us_bearing)
        wait = self.config.echo_steps * self.config.step_period
        for k, step in enumerate(steps):
            left, right = (us[k], 0.0) if even[k] else (0.0, us[k])
            entry = Entry(_clamp(ir[k]), _clamp(left), _clamp(right))
            self._pending.append(_Buffered(self.sweep_number, int(step), entry, float(times[k]), float(times[k]) + wait))

    def advance(self, t: float):
        """Run the turret up to sim time ``t``."""
        if t < self._time:
            return
        c = self.config
        if not self._sleeping and t - self._last_request > c.connection_timeout:
            self._fall_asleep(self._last_request + c.connection_timeout)
        if not self._sleeping:
            due_steps, due_times = [], []
            while self._homing_until is None and self._next_step <= c.max_position:
                step_time = self._sweep_start + self._next_step * c.step_period
                if step_time > t:
                    break
                if self._next_step == 0:
                    self.sweep_number = (self.sweep_number + 1) % 256
                due_steps.append(self._next_step)
                due_times.append(step_time)
                self._next_step += 1
            self._measure(due_steps, due_times)
            if self._homing_until is None and self._next_step > c.max_position:
                # Homing starts after the last entry's echo window; the ring may still hold data.
                end = self._sweep_start + (c.max_position + c.echo_steps) * c.step_period
                self._homing_until = end + c.homing_time
            if self._homing_until is not None and t >= self._homing_until:
                self._start_sweep(self._homing_until)
                self.advance(t)
        while self._pending and self._pending[0].ready <= t:
            item = self._pending.popleft()
            self._ring.append(item)  # a full ring drops its oldest entry, as the firmware does
            self._last_position = item.position
        self._time = t

    def step(self, time: float):
        """The simulation's device hook (``sim.add_device``): run the turret to ``time``."""
        self.advance(time)

    def _fall_asleep(self, at: float):
        self._sleeping = True
        self._pending.clear()
        self._ring.clear()

    @property
    def sleeping(self) -> bool:
        return self._sleeping

    # --- serial -------------------------------------------------------------------------------
    def receive(self, data: bytes, t: float) -> bytes:
        """Bytes from the host at sim time ``t``; returns the answer bytes (maybe empty)."""
        self.advance(t)
        out = bytearray()
        for byte in data:
            if self._request_sync and byte == REQUEST[1]:
                out += self._answer(t)
            self._request_sync = byte == REQUEST[0]
        return bytes(out)

    def _answer(self, t: float) -> bytes:
        if self._sleeping:
            # The request byte wakes it; it answers from its (empty) buffer and homes again.
            self._sleeping = False
            self._start_sweep(t + self.config.homing_time)
        self._last_request = t
        # A frame holds consecutive steps of one sweep (homing may start while the ring drains).
        items = []
        while self._ring and len(items) < self.config.entries_per_frame:
            head = self._ring[0]
            if items and (head.sweep != items[0].sweep or head.position != items[-1].position + 1):
                break
            items.append(self._ring.popleft())
        sweep = items[0].sweep if items else self.sweep_number
        if items:
            position = items[-1].position
            age_ms = min(0xFFFF, int(round((t - items[-1].taken) * 1000.0)))
        else:
            position = self._last_position
            age_ms = 0
        frame = Frame(sweep, position, self.config.max_position,
                      int(round(self.config.step_period * 1e6)), age_ms,
                      tuple(item.entry for item in items))
        return encode_frame(frame)


def _clamp(metres: float) -> float:
    """Readings as the firmware stores them: whole millimetres in a uint16, 0 = none."""
    if not metres or metres < 0 or math.isnan(metres) or math.isinf(metres):
        return 0.0
    return min(round(metres * 1000.0), 0xFFFF) / 1000.0


@register_device("nano_lidar")
class NanoLidarDevice(SerialDevice):
    """The emulated Nano on the simulator's device layer (a pty at 115200 baud on sim time).

    Options (``devices: {nano_lidar: {...}}`` of the simulator node, or ``start_device``): the
    fields of :class:`NanoLidarConfig` (e.g. ``sweep_period: 2.0``).
    """
    baudrate = 115200

    def __init__(self, sim, **options):
        options = dict(options)
        options.pop("link", None)  # the port's, not ours
        try:
            config = NanoLidarConfig(**options)
        except TypeError as error:
            raise ValueError(f"nano_lidar: bad option: {error}") from None
        super().__init__(sim, **options)
        self.nano = NanoLidar(SimTurretPhysics(sim), config, start_time=sim.time)

    def on_receive(self, data: bytes, now: float):
        answer = self.nano.receive(data, now)
        if answer:
            self.send(answer)

    def update(self, now: float):
        self.nano.advance(now)


class InProcessHost:
    """The driver's request loop without a serial line or ROS, for tests and benchmarks: every
    ``poll_period`` of sim time it asks the emulated Nano (draining it while frames come back
    non-empty, as the driver node does) and hands each decoded frame to ``on_frame(frame, t)``."""

    def __init__(self, sim, nano: NanoLidar, on_frame, poll_period: float = 0.02):
        self.nano = nano
        self.on_frame = on_frame
        self.poll_period = poll_period
        self.decoder = FrameDecoder()
        self._next_poll = sim.time
        sim.add_step_hook(self._hook)

    def _hook(self, sim):
        t = sim.time
        if t + 1e-9 < self._next_poll:
            return
        self._next_poll += self.poll_period
        while True:
            frames = self.decoder.feed(self.nano.receive(REQUEST, t))
            for frame in frames:
                self.on_frame(frame, t)
            if not any(frame.entries for frame in frames):
                break


@dataclass
class ScanRun:
    """What :func:`scan_world` returns: scans per driver config and the poses behind them."""
    sim: object
    scans: Dict[object, List]                 # config name -> final `scan` outputs in order
    truth: np.ndarray                         # (t, x, y, yaw) of laser_link in map, per physics step
    odom: np.ndarray                          # (t, x, y, yaw) of laser_link from dead reckoning
    frames: List                              # (frame, receive time) as the host got them

    @staticmethod
    def _interpolate(table, times):
        times = np.asarray(times, dtype=float)
        return (np.interp(times, table[:, 0], table[:, 1]), np.interp(times, table[:, 0], table[:, 2]),
                np.interp(times, table[:, 0], np.unwrap(table[:, 3])))

    def true_pose(self, t: float):
        """laser_link (x, y, yaw) in the map frame at sim time ``t``."""
        return tuple(float(v[0]) for v in self._interpolate(self.truth, [t]))

    def odom_poses(self, times):
        """laser_link (x, y, yaw) arrays in the odom frame (dead reckoning from the issued steps,
        as the interface node's odometry) - the driver's ``pose_at``."""
        return self._interpolate(self.odom, times)


def scan_world(world, duration: float, wheel_speeds=(0.0, 0.0), configs=None, seed: int = 3,
               nano_config: NanoLidarConfig = NanoLidarConfig(), poll_period: float = 0.02) -> ScanRun:
    """Drive the emulated Nano and the driver core in a simulated world, without ROS.

    ``world``: a built-in name or World; ``wheel_speeds`` (left, right) [rad/s] held for
    ``duration`` s of sim time; ``configs``: {name: DriverConfig} - every driver gets the same
    frames, so their scans differ only by configuration. Motion compensation uses the odometry.
    """
    from three_sd_lidar.config import DriverConfig
    from three_sd_lidar.driver import Driver
    from three_sd_lidar.evaluation import laser_pose_in

    from ..robot import integrate_steps
    from ..simulation import Simulation
    from ..world import load_world

    sim = Simulation(load_world(world) if isinstance(world, str) else world, seed=seed)
    nano = NanoLidar(SimTurretPhysics(sim), nano_config, start_time=sim.time)
    sim.add_device(nano)
    turret = sim.dims.turret
    truth, odom = [], []
    state = {"pose": sim.robot.pose, "steps": np.array(sim.robot.issued_steps, dtype=float)}

    def record(s):
        steps = np.array(s.robot.issued_steps, dtype=float)
        d = steps - state["steps"]
        state["steps"] = steps
        state["pose"] = integrate_steps(state["pose"], d[0], d[1], s.dims)
        p, q = s.robot.pose, state["pose"]
        truth.append((s.time, *laser_pose_in((p.x, p.y, p.yaw), turret.x, turret.y)))
        odom.append((s.time, *laser_pose_in((q.x, q.y, q.yaw), turret.x, turret.y)))

    record(sim)
    sim.add_step_hook(record)
    run = ScanRun(sim, {}, np.empty((0, 4)), np.empty((0, 4)), [])
    drivers = {name: Driver(config) for name, config in (configs or {"default": DriverConfig.defaults()}).items()}
    run.scans = {name: [] for name in drivers}

    def pose_at(times):
        return ScanRun._interpolate(np.array(odom), times)

    def on_frame(frame, t):
        run.frames.append((frame, t))
        for name, driver in drivers.items():
            run.scans[name] += [o.scan for o in driver.add_frame(frame, t, pose_at) if o.topic == "scan"]

    InProcessHost(sim, nano, on_frame, poll_period)
    sim.set_wheel_speeds(*wheel_speeds)
    sim.run_for(duration)
    run.truth, run.odom = np.array(truth), np.array(odom)
    return run


def tall_geometry(sim):
    """(seg_a, seg_b, circ_center, circ_radius) of the obstacles that reach the scan plane."""
    g = sim.world.geometry
    h = sim.dims.turret.height_above_ground
    seg = g.seg_height > h
    circ = g.circ_height > h
    return g.seg_a[seg], g.seg_b[seg], g.circ_center[circ], g.circ_radius[circ]
