"""The differential-drive base controller of the interface node, ROS-free.

It replaces the thesis's ros_control RobotHW + diff_drive_controller: body velocity commands are
limited in speed and acceleration (diff_drive_controller's SpeedLimiter, same parameter names),
turned into wheel speeds for the Mega's stepper setpoints, and the Mega's cumulative step counts
are integrated into odometry::

    >>> from rosshaun_description.dimensions import load_dimensions
    >>> params = BaseControllerParams.from_params(lambda name, default: default, load_dimensions())
    >>> left, right = body_to_wheels(0.0975, 0.0, params)
    >>> round(left, 6), round(right, 6)
    (1.0, 1.0)
"""
import math
import statistics
from collections import deque
from dataclasses import dataclass
from typing import Callable, Optional, Sequence, Tuple

INT32_RANGE = 1 << 32


class ParameterError(ValueError):
    """A node parameter is out of range (the parameter is named)."""


@dataclass(frozen=True)
class SpeedLimits:
    """Limits of one body velocity component, as diff_drive_controller's ``linear/x/*``."""

    has_velocity_limits: bool
    max_velocity: float
    min_velocity: float
    has_acceleration_limits: bool
    max_acceleration: float
    min_acceleration: float

    def limit(self, target: float, previous: float, dt: float) -> float:
        value = target
        if self.has_velocity_limits:
            value = min(max(value, self.min_velocity), self.max_velocity)
        if self.has_acceleration_limits:  # also at dt == 0: no jump on the first update
            value = min(max(value, previous + self.min_acceleration * dt), previous + self.max_acceleration * dt)
        return value


# name, default, meaning: the one place for the interface node's parameters (README table).
PARAMETERS = (
    ("wheel_separation", None, "distance between the wheels' contact points [m]; default robot.yaml drive.wheel_separation"),
    ("wheel_radius", None, "drive wheel radius [m]; default robot.yaml drive.wheel_radius"),
    ("wheel_separation_multiplier", 1.0, "calibration factor on wheel_separation"),
    ("wheel_radius_multiplier", 1.0, "calibration factor on wheel_radius"),
    ("steps_per_wheel_rev", None, "microsteps per wheel revolution U = S M delta; default from robot.yaml drive"),
    ("max_wheel_speed", None, "wheel speed limit [rad/s], both wheels scaled together; default robot.yaml"),
    ("linear/x/has_velocity_limits", True, "limit the forward speed"),
    ("linear/x/max_velocity", 0.4, "forward speed limit [m/s]"),
    ("linear/x/min_velocity", -0.4, "reverse speed limit [m/s] (negative)"),
    ("linear/x/has_acceleration_limits", True, "limit the forward acceleration"),
    ("linear/x/max_acceleration", 0.5, "acceleration limit [m/s^2]"),
    ("linear/x/min_acceleration", -0.5, "deceleration limit [m/s^2] (negative)"),
    ("angular/z/has_velocity_limits", True, "limit the turn rate"),
    ("angular/z/max_velocity", 1.5, "turn rate limit [rad/s]"),
    ("angular/z/min_velocity", -1.5, "turn rate limit clockwise [rad/s] (negative)"),
    ("angular/z/has_acceleration_limits", True, "limit the angular acceleration"),
    ("angular/z/max_acceleration", 3.0, "angular acceleration limit [rad/s^2]"),
    ("angular/z/min_acceleration", -3.0, "angular deceleration limit [rad/s^2] (negative)"),
    ("cmd_vel_timeout", 0.5, "brake to zero when no cmd_vel arrived for this long [s]"),
    ("publish_rate", 20.0, "stepper_setpoint rate [Hz]"),
    ("pose_covariance_diagonal", [0.001, 0.001, 1.0e6, 1.0e6, 1.0e6, 0.03], "odom pose covariance (x y z roll pitch yaw)"),
    ("twist_covariance_diagonal", [0.001, 0.001, 1.0e6, 1.0e6, 1.0e6, 0.03], "odom twist covariance"),
    ("odom_frame_id", "odom", "frame of the odometry pose"),
    ("base_frame_id", "base_link", "child frame of the odometry"),
    ("enable_odom_tf", True, "broadcast odom -> base_link (turn off when odom_fusion owns it)"),
)


@dataclass(frozen=True)
class BaseControllerParams:
    wheel_separation: float
    wheel_radius: float
    steps_per_wheel_rev: float
    max_wheel_speed: float
    linear: SpeedLimits
    angular: SpeedLimits
    cmd_vel_timeout: float
    publish_rate: float
    pose_covariance_diagonal: Tuple[float, ...]
    twist_covariance_diagonal: Tuple[float, ...]
    odom_frame_id: str
    base_frame_id: str
    enable_odom_tf: bool

    @property
    def metres_per_step(self) -> float:
        return 2.0 * math.pi * self.wheel_radius / self.steps_per_wheel_rev

    @classmethod
    def from_params(cls, get: Callable, dims) -> "BaseControllerParams":
        """``get(name, default)`` reads one private parameter; ``dims`` are the robot dimensions."""
        defaults = {
            "wheel_separation": dims.drive.wheel_separation,
            "wheel_radius": dims.drive.wheel_radius,
            "steps_per_wheel_rev": dims.drive.steps_per_wheel_rev,
            "max_wheel_speed": dims.drive.max_wheel_speed,
        }
        values = {}
        for name, default, _ in PARAMETERS:
            values[name] = get(name, defaults.get(name, default))

        def positive(name):
            value = values[name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 or not math.isfinite(value):
                raise ParameterError(f"~{name}: must be a number > 0, got {value!r}")
            return float(value)

        def number(name, sign):
            value = values[name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ParameterError(f"~{name}: must be a finite number, got {value!r}")
            if value * sign < 0:
                raise ParameterError(f"~{name}: must be {'>=' if sign > 0 else '<='} 0, got {value!r}")
            return float(value)

        def limits(prefix):
            return SpeedLimits(
                bool(values[f"{prefix}/has_velocity_limits"]), number(f"{prefix}/max_velocity", 1),
                number(f"{prefix}/min_velocity", -1), bool(values[f"{prefix}/has_acceleration_limits"]),
                number(f"{prefix}/max_acceleration", 1), number(f"{prefix}/min_acceleration", -1))

        def diagonal(name):
            value = values[name]
            if not isinstance(value, (list, tuple)) or len(value) != 6 or any(
                    isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 for v in value):
                raise ParameterError(f"~{name}: must be a list of 6 numbers >= 0, got {value!r}")
            return tuple(float(v) for v in value)

        for name in ("odom_frame_id", "base_frame_id"):
            if not isinstance(values[name], str) or not values[name]:
                raise ParameterError(f"~{name}: must be a frame name, got {values[name]!r}")
        return cls(
            wheel_separation=positive("wheel_separation") * positive("wheel_separation_multiplier"),
            wheel_radius=positive("wheel_radius") * positive("wheel_radius_multiplier"),
            steps_per_wheel_rev=positive("steps_per_wheel_rev"),
            max_wheel_speed=positive("max_wheel_speed"),
            linear=limits("linear/x"),
            angular=limits("angular/z"),
            cmd_vel_timeout=positive("cmd_vel_timeout"),
            publish_rate=positive("publish_rate"),
            pose_covariance_diagonal=diagonal("pose_covariance_diagonal"),
            twist_covariance_diagonal=diagonal("twist_covariance_diagonal"),
            odom_frame_id=values["odom_frame_id"],
            base_frame_id=values["base_frame_id"],
            enable_odom_tf=bool(values["enable_odom_tf"]),
        )


def body_to_wheels(linear: float, angular: float, params: BaseControllerParams) -> Tuple[float, float]:
    """Wheel angular velocities [rad/s] (left, right) for a body twist, scaled together to the
    wheel speed limit so the commanded curvature is kept."""
    half = params.wheel_separation / 2.0
    left = (linear - angular * half) / params.wheel_radius
    right = (linear + angular * half) / params.wheel_radius
    fastest = max(abs(left), abs(right))
    if fastest > params.max_wheel_speed:
        scale = params.max_wheel_speed / fastest
        left *= scale
        right *= scale
    return left, right


class WheelCommander:
    """cmd_vel in, limited wheel speeds out; brakes (within the acceleration limits) to zero when
    commands stop for ``cmd_vel_timeout``."""

    def __init__(self, params: BaseControllerParams):
        self._params = params
        self._target = (0.0, 0.0)
        self._last_cmd_time: Optional[float] = None
        self._last_update: Optional[float] = None
        self._linear = 0.0
        self._angular = 0.0

    @property
    def body_velocity(self) -> Tuple[float, float]:
        """The limited (linear, angular) velocity of the last update."""
        return self._linear, self._angular

    def command(self, linear: float, angular: float, now: float) -> None:
        if not (math.isfinite(linear) and math.isfinite(angular)):
            return  # a NaN must never reach the motors; the timeout then brakes
        self._target = (linear, angular)
        self._last_cmd_time = now

    def update(self, now: float) -> Tuple[float, float]:
        p = self._params
        dt = 0.0 if self._last_update is None else max(0.0, now - self._last_update)
        self._last_update = now
        target = self._target
        if self._last_cmd_time is None or now - self._last_cmd_time > p.cmd_vel_timeout:
            target = (0.0, 0.0)
        self._linear = p.linear.limit(target[0], self._linear, dt)
        self._angular = p.angular.limit(target[1], self._angular, dt)
        return body_to_wheels(self._linear, self._angular, p)


def step_delta(new: int, old: int) -> int:
    """Difference of two int32 cumulative step counters across their wrap-around."""
    return (new - old + (INT32_RANGE >> 1)) % INT32_RANGE - (INT32_RANGE >> 1)


@dataclass(frozen=True)
class OdometryState:
    x: float
    y: float
    yaw: float
    linear: float   # [m/s]
    angular: float  # [rad/s]


class StepOdometry:
    """Dead reckoning from the Mega's cumulative step counters (no encoders on the robot).

    The velocities divide each step delta by the interval between the counts' stamps. The Mega
    stamps them with rosserial's synced clock, which jumps by tens of milliseconds whenever a
    time sync lands, while it samples the counts at its own steady feedback period: an interval
    that is no whole number of the recent usual one (within INTERVAL_SLACK of it) is taken to be
    the whole number of them it holds, at least one (a clock step; a dropped frame is two). Without this, a
    sync that set the clock back 40 ms during a turn at 0.8 rad/s reported 3.7 rad/s for one
    sample, and odom_fusion, trusting it, ended the turn 16 degrees off."""

    INTERVAL_HISTORY = 16   # recent intervals the usual one is the median of
    INTERVAL_SLACK = 0.3    # of the usual interval

    def __init__(self, params: BaseControllerParams):
        self._params = params
        self._last: Optional[Tuple[int, int, float]] = None
        self._intervals = deque(maxlen=self.INTERVAL_HISTORY)
        self.x = self.y = self.yaw = 0.0
        self.linear = self.angular = 0.0

    def reset(self) -> None:
        self._last = None
        self._intervals.clear()
        self.x = self.y = self.yaw = 0.0
        self.linear = self.angular = 0.0

    def _sample_interval(self, dt: float) -> float:
        """The time the counts' delta took: ``dt``, or the whole number of usual intervals
        closest to it where a clock step distorted it."""
        if len(self._intervals) < 4:
            if dt > 0.0:
                self._intervals.append(dt)
            return dt
        usual = statistics.median(self._intervals)
        periods = max(1, round(dt / usual))
        if abs(dt - periods * usual) <= self.INTERVAL_SLACK * usual:
            if periods == 1:
                self._intervals.append(dt)
            return dt
        # A step: the whole periods it holds (a clock set forward adds less than one).
        return max(1, math.floor(dt / usual)) * usual

    def update(self, left_steps: int, right_steps: int, stamp: float) -> OdometryState:
        if self._last is None:
            self._last = (left_steps, right_steps, stamp)
            return self.state()
        left0, right0, t0 = self._last
        self._last = (left_steps, right_steps, stamp)
        m = self._params.metres_per_step
        d_left = step_delta(left_steps, left0) * m
        d_right = step_delta(right_steps, right0) * m
        distance = 0.5 * (d_left + d_right)
        turn = (d_right - d_left) / self._params.wheel_separation
        # Midpoint (second-order Runge-Kutta) integration of the arc.
        heading = self.yaw + 0.5 * turn
        self.x += distance * math.cos(heading)
        self.y += distance * math.sin(heading)
        self.yaw = math.atan2(math.sin(self.yaw + turn), math.cos(self.yaw + turn))
        dt = self._sample_interval(stamp - t0)
        if dt > 0.0:
            self.linear = distance / dt
            self.angular = turn / dt
        return self.state()

    def state(self) -> OdometryState:
        return OdometryState(self.x, self.y, self.yaw, self.linear, self.angular)


def covariance_matrix(diagonal: Sequence[float]) -> Tuple[float, ...]:
    """Row-major 6x6 covariance with the given diagonal, as Odometry's pose/twist covariance."""
    matrix = [0.0] * 36
    for i, value in enumerate(diagonal):
        matrix[7 * i] = float(value)
    return tuple(matrix)
