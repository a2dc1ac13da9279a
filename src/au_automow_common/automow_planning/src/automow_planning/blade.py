"""The blade interlock of ``cutter_control`` (no ROS): whether to ask state_mux for MOW.

The blade may spin only while all of these hold, checked on every tick:

* the whole cutter disc lies inside the cut area (not just its centre, not the boundary), now
  and where the robot's current motion - its arc, or straight on - takes it within
  ``lookahead`` seconds (decisions are sent only every 1 / ``rate`` s, and the relay takes time);
  a robot at a standstill may also start to turn in place either way (at ``yaw_acceleration``);
* the controller reports RUN or MOW on ``ardu_status`` (so BLOCKED after a bumper hit, ERROR
  after an e-stop, IDLE, SLEEP and INIT are never overridden), and that report is fresh;
* the robot's pose is fresh (at most ``pose_timeout`` old; a pose that old is carried on to now
  along the robot's motion before the disc is checked) and localization is confident: the
  largest eigenvalue of amcl's x-y covariance is below ``max_position_variance``;
* the scans fit the map (``ScanFitGate``): once amcl's ``~scan_fit`` fell below
  ``min_scan_fit`` for ``scan_fit_misses`` scans in a row, the blade stays off until a scan fits
  again. amcl's covariance says how
  spread its particles are, not whether they are in the right place: a cloud that jumped beside
  a trunk stays tight while it is metres off (demo session 10, run 1: 301 s of blade outside the
  cut area, mowing across the lawn and the flower bed while lost).

    >>> from shapely.geometry import box
    >>> check = BladeInterlock(box(0, 0, 10, 10), Cutter(0.3, 0.12, 0.0), BladeParams())
    >>> check.decide(now=1.0, pose=(5.0, 5.0, 0.0), pose_time=1.0, state=3, state_time=1.0,
    ...              variance=0.01).on
    True
"""
import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point
from shapely.prepared import prep

from .plan import Cutter, read_ranged_params

LOOKAHEAD_SAMPLES = 3  # points checked along the predicted arc (a turn can swing out and back)
# [m/s] slower than this, the robot may be about to turn in place: braking at move_base's
# acc_lim_x (0.5 m/s^2) it stops within the look-ahead (0.2 s) and may turn before the next
# decision reaches the relay (0.05 m/s let the blade run for the first 0.06 s of a turn in
# place at a lap's start on the cut area's edge in the coverage bench)
STANDSTILL = 0.1
RUN = 2   # rosshaun_msgs/ControllerState.RUN
MOW = 3   # rosshaun_msgs/ControllerState.MOW


@dataclass(frozen=True)
class BladeParams:
    """cutter_control's parameters. ``from_params(get)`` reads and validates them."""

    max_position_variance: float = 0.04  # ~max_position_variance [m^2]: amcl x-y covariance limit
    # ~pose_timeout [s]: older robot pose -> blade off. The demo's map -> base_link (odometry
    # through rosserial at real-time factor 4) was over 0.5 s old 3.3 % of the time (p99 0.8 s):
    # 0.5 switched the blade off 455 times in one mow; a pose up to 1 s old is dead-reckoned.
    pose_timeout: float = 1.0
    status_timeout: float = 1.0          # ~status_timeout [s]: older ardu_status -> blade off
    covariance_timeout: float = 30.0     # ~covariance_timeout [s]: older amcl_pose -> blade off
    rate: float = 20.0                   # ~rate [Hz]: decisions sent to state_mux (timeout 1.5 s)
    lookahead: float = 0.2               # ~lookahead [s]: the disc must stay inside this far ahead
    yaw_acceleration: float = 1.5        # ~yaw_acceleration [rad/s^2]: a stopped robot may start to turn
                                         # in place this fast (move_base's acc_lim_theta)
    # ~min_scan_fit: amcl's ~scan_fit (share of a scan's end points on the map's obstacles) below
    # this switches the blade off until a scan fits again; 0 disables
    # (bench/amcl's garden lanes on a demo's SLAM map: at amcl's estimate the median fit is 0.95
    # and 1 % of scans fall below 0.5; 1 m or 45 deg off, 84-89 % do); ~scan_fit_misses such scans
    # in a row mean lost (one alone, every ~100th scan, would cost the blade 2 s each time)
    min_scan_fit: float = 0.5
    scan_fit_misses: int = 2

    _RANGES = {"max_position_variance": (1e-6, 100.0), "pose_timeout": (0.01, 10.0), "lookahead": (0.0, 5.0),
               "yaw_acceleration": (0.0, 100.0), "min_scan_fit": (0.0, 1.0), "scan_fit_misses": (1, 100),
               "status_timeout": (0.01, 10.0), "covariance_timeout": (0.1, 3600.0), "rate": (1.0, 100.0)}

    @classmethod
    def from_params(cls, get):
        return read_ranged_params(cls, get)


@dataclass(frozen=True)
class Decision:
    on: bool
    reason: str


def position_variance(covariance):
    """Largest eigenvalue of the x-y block of a row-major 6x6 pose covariance."""
    c = np.asarray(covariance, dtype=float).reshape(6, 6)[:2, :2]
    return float(np.linalg.eigvalsh(0.5 * (c + c.T)).max())


def disc_centre(pose, cutter: Cutter):
    """The blade disc's centre in the map frame for base_link pose (x, y, yaw)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * cutter.x - s * cutter.y, y + s * cutter.x + c * cutter.y


def predict(pose, velocity, dt):
    """Pose after ``dt`` s of constant (v, omega) from (x, y, yaw) (exact arc)."""
    x, y, yaw = pose
    v, omega = velocity
    if abs(omega) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    yaw1 = yaw + omega * dt
    radius = v / omega
    return x + radius * (math.sin(yaw1) - math.sin(yaw)), y - radius * (math.cos(yaw1) - math.cos(yaw)), yaw1


def velocity_between(pose0, pose1, dt):
    """(v, omega) that took base_link from ``pose0`` to ``pose1`` in ``dt`` s (forward = +)."""
    if dt <= 0.0:
        return 0.0, 0.0
    dx, dy = pose1[0] - pose0[0], pose1[1] - pose0[1]
    dyaw = math.atan2(math.sin(pose1[2] - pose0[2]), math.cos(pose1[2] - pose0[2]))
    chord = dx * math.cos(pose0[2] + dyaw / 2) + dy * math.sin(pose0[2] + dyaw / 2)
    half = dyaw / 2
    arc = chord * half / math.sin(half) if abs(half) > 1e-9 else chord
    return arc / dt, dyaw / dt


class ScanFitGate:
    """Whether the scans fit the map, from amcl's ``~scan_fit`` values: ``misses`` fits in a row
    below ``min_fit`` latch "lost"; only a fit at or above it clears that. NaN (a scan with too
    few end points, on open lawn) changes nothing: a robot lost beside a tree stays lost in the
    open. Before any value (no amcl, or another localization) the scans count as fitting.

    >>> gate = ScanFitGate(0.5, misses=2)
    >>> gate.feed(0.3); gate.ok
    True
    >>> gate.feed(0.2); gate.ok
    False
    >>> gate.feed(float("nan")); gate.ok
    False
    >>> gate.feed(0.8); gate.ok
    True
    """

    def __init__(self, min_fit: float, misses: int = 1):
        self.min_fit = float(min_fit)
        self.misses = int(misses)
        self.ok = True
        self.last = None
        self._below = 0

    def feed(self, fit: float) -> None:
        if math.isnan(fit):
            return
        self.last = float(fit)
        if self.min_fit <= 0.0 or fit >= self.min_fit:
            self._below, self.ok = 0, True
            return
        self._below += 1
        if self._below >= self.misses:
            self.ok = False


class BladeInterlock:
    def __init__(self, cut_area, cutter: Cutter, params: BladeParams):
        self._cut = cut_area
        self._cut_prepared = prep(cut_area)
        self._outline = cut_area.boundary
        self._cutter = cutter
        self._params = params

    def disc_inside(self, pose) -> bool:
        centre = Point(disc_centre(pose, self._cutter))
        return self._cut_prepared.contains(centre) and self._outline.distance(centre) >= self._cutter.radius

    def decide(self, now, pose, pose_time, state, state_time, variance, variance_time=None,
               velocity=None, scan_fit: ScanFitGate = None) -> Decision:
        """``velocity``: (v, omega) of base_link [m/s, rad/s], if known, for the look-ahead;
        ``scan_fit``: the gate fed with amcl's ~scan_fit, if any."""
        p = self._params
        if state is None or now - state_time > p.status_timeout:
            return Decision(False, "no fresh ardu_status")
        if state not in (RUN, MOW):
            return Decision(False, f"controller state {state} is neither RUN nor MOW")
        if pose is None or now - pose_time > p.pose_timeout:
            return Decision(False, "no fresh robot pose")
        if variance is None or (variance_time is not None and now - variance_time > p.covariance_timeout):
            return Decision(False, "no localization covariance")
        if not variance < p.max_position_variance:
            return Decision(False, f"localization too uncertain ({variance:.3f} m^2)")
        if scan_fit is not None and not scan_fit.ok:
            return Decision(False, f"the scans do not fit the map (fit {scan_fit.last:.2f} < {scan_fit.min_fit:.2f}): lost?")
        if velocity is not None and now > pose_time:
            pose = predict(pose, velocity, now - pose_time)   # where the stale pose's motion took it
        if not self.disc_inside(pose):
            return Decision(False, "cutter disc not inside the cut area")
        if velocity is not None and p.lookahead > 0.0:
            # along the current arc and straight on: a local planner leaving an arc straightens
            # out, which can swing the disc out where the arc alone would keep it in
            motions = [velocity, (velocity[0], 0.0)]
            if abs(velocity[0]) < STANDSTILL:
                # a stopped robot (a corner, a lap's start) may start to turn in place either way
                # at any moment: the decision reaches the relay before the turn shows in velocity
                t = p.lookahead
                turn = abs(velocity[1]) + 0.5 * p.yaw_acceleration * t
                motions += [(0.0, turn), (0.0, -turn)]
            for motion in motions:
                for k in range(1, LOOKAHEAD_SAMPLES + 1):
                    if not self.disc_inside(predict(pose, motion, p.lookahead * k / LOOKAHEAD_SAMPLES)):
                        return Decision(False, "cutter disc about to leave the cut area")
        return Decision(True, "inside the cut area")
