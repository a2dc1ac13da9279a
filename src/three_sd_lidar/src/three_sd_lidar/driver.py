"""The driver's ROS-free core: frames -> sweeps -> filtered, motion-compensated scans.

Thesis listing 4.3: the host asks the Nano for its buffer, adds each (position, ir, us_left,
us_right) to the sweep and, when the position reaches MAX, filters and publishes. Added here:
each ray gets a time stamp (the Nano reports the step period and the age of its newest entry),
so the scan can be re-projected to the pose at its first ray (motion compensation), and finished
sectors of a sweep can be published before the sweep ends (partial sectors).
"""
import math
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Tuple

import numpy as np

from three_sd_lidar import filters
from three_sd_lidar.config import DriverConfig
from three_sd_lidar.protocol import Frame

# pose_at(times) -> (x, y, yaw) arrays of laser_link in the odom frame, or None if unknown.
PoseLookup = Callable[[np.ndarray], Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]]


@dataclass(frozen=True)
class Scan:
    """A LaserScan's content. ``ranges`` in metres, 0 where there is no value."""
    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    stamp: float            # time of the first ray [s]
    time_increment: float   # time between rays [s]; 0 once rays are re-projected to the stamp
    scan_time: float        # time between sweeps [s]

    @property
    def angle_max(self) -> float:
        return self.angle_min + (len(self.ranges) - 1) * self.angle_increment

    @property
    def angles(self) -> np.ndarray:
        return self.angle_min + np.arange(len(self.ranges)) * self.angle_increment


@dataclass(frozen=True)
class Sweep:
    """One sweep's readings per turret step (= ray); 0 where nothing was received."""
    number: int
    ir: np.ndarray
    us_left: np.ndarray
    us_right: np.ndarray
    times: np.ndarray       # time each step was measured [s] (fitted over the received ones)
    received: np.ndarray    # bool per step
    step_period: float      # [s]
    complete: bool          # the end-of-sweep entry (position == MAX) arrived


@dataclass
class DriverStats:
    sweeps: int = 0
    incomplete_sweeps: int = 0  # ended by a new sweep number before MAX arrived
    missing_steps: int = 0      # steps of finished sweeps that never arrived (lost frames)
    stale_entries: int = 0      # entries for steps already received (ignored)
    uncompensated: int = 0      # scans published without motion compensation (no odom pose)


class SweepAssembler:
    """Collects frames into sweeps; a sweep ends at MAX or when a new sweep number appears."""

    def __init__(self, ray_count: int, stats: DriverStats):
        self.ray_count = ray_count
        self.stats = stats
        self._number = None
        self._reset()

    def _reset(self):
        n = self.ray_count
        self._ir = np.zeros(n)
        self._left = np.zeros(n)
        self._right = np.zeros(n)
        self._time_estimates = np.full(n, np.nan)
        self._received = np.zeros(n, dtype=bool)
        self._step_period = None
        self._done = False

    @property
    def received_upto(self) -> int:
        """One past the highest step received in the current sweep (0 if none)."""
        idx = np.flatnonzero(self._received)
        return int(idx[-1]) + 1 if len(idx) else 0

    def add(self, frame: Frame, receive_time: float) -> List[Sweep]:
        """Add one frame received at ``receive_time``; returns the sweeps it finished."""
        finished = []
        if frame.sweep != self._number:
            if self._number is not None and self._received.any() and not self._done:
                self.stats.incomplete_sweeps += 1
                finished.append(self._finish(complete=False))
            self._number = frame.sweep
            self._reset()
        if not frame.entries or self._done:
            return finished
        self._step_period = frame.step_us * 1e-6
        newest = receive_time - frame.age_ms * 1e-3
        for k, entry in enumerate(frame.entries):
            step = frame.first_position + k
            if step >= self.ray_count:
                continue  # beyond ~sweep_max
            if self._received[step]:
                self.stats.stale_entries += 1
                continue
            self._ir[step] = entry.ir
            self._left[step] = entry.us_left
            self._right[step] = entry.us_right
            self._time_estimates[step] = newest - (frame.position - step) * self._step_period
            self._received[step] = True
        if frame.ends_sweep or self._received[-1]:
            finished.append(self._finish(complete=True))
            self._done = True
        return finished

    def snapshot(self) -> Optional[Sweep]:
        """The sweep in progress so far (for partial sectors); None once it has finished."""
        if self._done or not self._received.any():
            return None
        return self._sweep(complete=False)

    def _sweep(self, complete: bool) -> Sweep:
        steps = np.arange(self.ray_count)
        ok = self._received
        # One time line for the sweep: steps are evenly spaced, and the median over all frames'
        # estimates is robust to a frame that was answered late.
        start = float(np.median(self._time_estimates[ok] - steps[ok] * self._step_period))
        return Sweep(self._number, self._ir.copy(), self._left.copy(), self._right.copy(),
                     start + steps * self._step_period, ok.copy(), self._step_period, complete)

    def _finish(self, complete: bool) -> Sweep:
        sweep = self._sweep(complete)
        self.stats.sweeps += 1
        self.stats.missing_steps += int(self.ray_count - sweep.received.sum()) if complete else \
            int(np.flatnonzero(sweep.received)[-1] + 1 - sweep.received.sum())
        return sweep


def reproject(ranges: np.ndarray, angles: np.ndarray, poses, reference, angle_min: float,
              increment: float, bins: int) -> np.ndarray:
    """Motion compensation: move each ray's point, measured from its own pose, into the frame of
    the ``reference`` pose and put it into the fixed ray grid (nearest point per ray wins).

    ``poses`` = (x, y, yaw) arrays per ray and ``reference`` = (x0, y0, yaw0) of laser_link in
    a fixed frame. Returns ranges for ``bins`` rays from ``angle_min``; 0 where no point fell.
    """
    x, y, yaw = poses
    x0, y0, yaw0 = reference
    valid = ranges > 0
    r = ranges[valid]
    heading = yaw[valid] + angles[valid]
    px = x[valid] + r * np.cos(heading) - x0
    py = y[valid] + r * np.sin(heading) - y0
    c, s = math.cos(yaw0), math.sin(yaw0)
    lx, ly = c * px + s * py, -s * px + c * py
    bearing = np.arctan2(ly, lx)
    index = np.round((bearing - angle_min) / increment).astype(int)
    inside = (index >= 0) & (index < bins)
    out = np.full(bins, np.inf)
    np.minimum.at(out, index[inside], np.hypot(lx, ly)[inside])
    out[np.isinf(out)] = 0.0
    return out


@dataclass(frozen=True)
class Stages:
    raw: Scan        # after the pre-filter (sector assignment + best_or_mean)
    filtered: Scan   # after the near-range filter
    final: Scan      # motion-compensated (if on) and gap-interpolated


class ScanPipeline:
    """The thesis's filter chain on a sweep (or a slice of it), plus motion compensation."""

    def __init__(self, config: DriverConfig):
        self.config = config
        self.layout = filters.SectorLayout.from_angles(config.ray_count, config.step_angle,
                                                       config.ultrasonic_offset)

    def fuse(self, sweep: Sweep) -> np.ndarray:
        c = self.config
        return filters.fuse_sweep(sweep.ir, sweep.us_left, sweep.us_right, self.layout, c.eps,
                                  c.weight, c.ir_min_range, c.us_fill_limit, c.us_support_window_steps,
                                  c.us_support_tolerance)

    def process(self, sweep: Sweep, scan_time: float, pose_at: Optional[PoseLookup] = None,
                lo: int = 0, hi: int = None, margin: int = 0) -> Tuple[Stages, bool]:
        """Filter rays ``lo..hi-1`` (with ``margin`` neighbours either side as context).

        Returns the stages and whether motion compensation was applied.
        """
        c = self.config
        n = c.ray_count
        hi = n if hi is None else hi
        a, b = max(0, lo - margin), min(n, hi + margin)
        fused = self.fuse(sweep)[a:b]
        near = filters.near_range_filter(fused, c.near_range_threshold, c.near_range_window_steps)
        angles = c.sweep_min + np.arange(a, b) * c.step_angle
        compensated = False
        shaped = near
        if c.motion_compensation and pose_at is not None:
            times = sweep.times[a:b]
            poses = pose_at(np.append(times, sweep.times[lo]))
            if poses is not None:
                x, y, yaw = (np.asarray(p, dtype=float) for p in poses)
                shaped = reproject(near, angles, (x[:-1], y[:-1], yaw[:-1]), (x[-1], y[-1], yaw[-1]),
                                   c.sweep_min + a * c.step_angle, c.step_angle, b - a)
                compensated = True
        final = filters.interpolate_gaps(shaped, c.step_angle, c.interpolation_max_steps)
        crop = slice(lo - a, hi - a)

        def scan(ranges, time_increment):
            return Scan(ranges[crop], c.sweep_min + lo * c.step_angle, c.step_angle,
                        float(sweep.times[lo]), time_increment, scan_time)

        period = sweep.step_period
        return Stages(scan(fused, period), scan(near, period),
                      scan(final, 0.0 if compensated else period)), compensated


@dataclass
class Output:
    topic: str   # raw_laser_scan, filter_laser_scan, scan or scan_sector
    scan: Scan


@dataclass
class Driver:
    """Feed it decoded frames; it returns what to publish."""
    config: DriverConfig
    stats: DriverStats = field(default_factory=DriverStats)

    def __post_init__(self):
        self.assembler = SweepAssembler(self.config.ray_count, self.stats)
        self.pipeline = ScanPipeline(self.config)
        self._last_stamp = None
        self._sweep_number = None
        self._next_sector = 0

    @property
    def sector_margin(self) -> int:
        """Rays past a sector's end that must have arrived before it is final: the right
        ultrasonic sensor sees a ray that many steps later, and the filters look that far."""
        c = self.config
        return self.pipeline.layout.us_offset_steps + max(c.interpolation_max_steps,
                                                          c.near_range_window_steps,
                                                          c.us_support_window_steps)

    def add_frame(self, frame: Frame, receive_time: float, pose_at: Optional[PoseLookup] = None) -> List[Output]:
        outputs = []
        for sweep in self.assembler.add(frame, receive_time):
            outputs += self._sweep_outputs(sweep, pose_at)
        if self.config.partial_sectors:
            outputs += self._sector_outputs(pose_at)
        return outputs

    def _scan_time(self, stamp: float, sweep: Sweep) -> float:
        if self._last_stamp is None or stamp <= self._last_stamp:
            return self.config.ray_count * sweep.step_period
        return stamp - self._last_stamp

    def _sweep_outputs(self, sweep: Sweep, pose_at) -> List[Output]:
        stamp = float(sweep.times[0])
        stages, compensated = self.pipeline.process(sweep, self._scan_time(stamp, sweep), pose_at)
        self._last_stamp = stamp
        if self.config.motion_compensation and not compensated:
            self.stats.uncompensated += 1
        outputs = [Output("raw_laser_scan", stages.raw), Output("filter_laser_scan", stages.filtered),
                   Output("scan", stages.final)]
        if self.config.partial_sectors and self._sweep_number == sweep.number:
            outputs += self._remaining_sectors(sweep, pose_at, upto=self.config.ray_count)
        self._sweep_number = None
        return outputs

    def _sector_outputs(self, pose_at) -> List[Output]:
        sweep = self.assembler.snapshot()
        if sweep is None:
            return []
        if sweep.number != self._sweep_number:
            self._sweep_number = sweep.number
            self._next_sector = 0
        return self._remaining_sectors(sweep, pose_at, upto=self.assembler.received_upto - self.sector_margin)

    def _remaining_sectors(self, sweep: Sweep, pose_at, upto: int) -> List[Output]:
        outputs = []
        width = self.config.sector_steps
        n = self.config.ray_count
        while self._next_sector < n:
            lo = self._next_sector
            hi = min(n, lo + width)
            if hi > upto:
                break
            stages, _ = self.pipeline.process(sweep, width * sweep.step_period, pose_at, lo, hi,
                                              margin=self.sector_margin)
            outputs.append(Output("scan_sector", stages.final))
            self._next_sector = hi
        return outputs

    def ultrasonic_readings(self, frame: Frame) -> List[Tuple[str, float, float, float]]:
        """(side, bearing [rad] in laser_link, range [m], age [s]) of the newest left and right
        pings in a frame. The firmware pings left on even steps and right on odd ones."""
        c = self.config
        readings = []
        for k in range(max(0, len(frame.entries) - 2), len(frame.entries)):
            step = frame.first_position + k
            entry = frame.entries[k]
            turret = c.sweep_min + step * c.step_angle
            age = frame.age_ms * 1e-3 + (frame.position - step) * frame.step_us * 1e-6
            if step % 2 == 0:
                readings.append(("left", turret + c.ultrasonic_offset, entry.us_left, age))
            else:
                readings.append(("right", turret - c.ultrasonic_offset, entry.us_right, age))
        return readings
