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
from typing import Deque, Protocol

from three_sd_lidar.protocol import MAX_ENTRIES, REQUEST, Entry, Frame, encode_frame

from rosshaun_description.dimensions import load_dimensions


class TurretPhysics(Protocol):
    """What the emulator needs from the simulator; bearings are in laser_link [rad]."""

    def ir_range(self, time: float, bearing: float) -> float:
        """The Sharp sensor's range [m] (0 = no reading) at sim ``time``."""

    def us_range(self, time: float, bearing: float) -> float:
        """An ultrasonic sensor's range [m] (0 = no echo) at sim ``time``."""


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

    def _measure(self, step: int, t: float):
        angle = self.turret_angle(step)
        offset = self.config.ultrasonic_offset
        ir = self.physics.ir_range(t, angle)
        left = self.physics.us_range(t, angle + offset) if step % 2 == 0 else 0.0
        right = self.physics.us_range(t, angle - offset) if step % 2 == 1 else 0.0
        entry = Entry(_clamp(ir), _clamp(left), _clamp(right))
        self._pending.append(_Buffered(self.sweep_number, step, entry, t, t + self.config.echo_steps * self.config.step_period))

    def advance(self, t: float):
        """Run the turret up to sim time ``t``."""
        if t < self._time:
            return
        c = self.config
        if not self._sleeping and t - self._last_request > c.connection_timeout:
            self._fall_asleep(self._last_request + c.connection_timeout)
        if not self._sleeping:
            while self._homing_until is None and self._next_step <= c.max_position:
                step_time = self._sweep_start + self._next_step * c.step_period
                if step_time > t:
                    break
                if self._next_step == 0:
                    self.sweep_number = (self.sweep_number + 1) % 256
                self._measure(self._next_step, step_time)
                self._next_step += 1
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

