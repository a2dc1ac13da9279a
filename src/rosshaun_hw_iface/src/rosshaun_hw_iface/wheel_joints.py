"""The drive wheels' joint angles from the Mega's step counts, ROS-free.

The robot has no encoders: the Mega's cumulative microstep counters (``stepper_feedback``) are
the only record of how far each wheel turned. robot_state_publisher needs the two continuous
wheel joints of rosshaun_description's URDF on ``joint_states`` to place the wheel links::

    >>> from rosshaun_description.dimensions import load_dimensions
    >>> joints = WheelJoints(WheelJointParams.from_params(lambda name, default: default, load_dimensions()))
    >>> joints.update(0, 0, 0.0).position
    (0.0, 0.0)
    >>> [round(a, 6) for a in joints.update(800, -1600, 1.0).position]  # a quarter and half turn
    [1.570796, -3.141593]

Angles are kept in [-pi, pi) from the step count modulo one revolution, so they do not lose
precision over a long mowing day; REP 103: positive = the wheel rolls the robot forward (both
joints turn about +y of base_link, as the step counters count forward steps positive).
"""
import math
from dataclasses import dataclass
from typing import Callable, Optional, Tuple

from rosshaun_hw_iface.base_controller import ParameterError, step_delta

# name, default, meaning: the one place for the wheel_joint_states node's parameters (README table).
PARAMETERS = (
    ("steps_per_wheel_rev", None, "microsteps per wheel revolution U = S M delta; default from robot.yaml drive (as the interface node)"),
    ("left_wheel_joint", "left_wheel_joint", "the URDF's continuous joint of the left drive wheel"),
    ("right_wheel_joint", "right_wheel_joint", "the URDF's continuous joint of the right drive wheel"),
    ("publish_rate", 10.0, "joint_states at most this often [Hz] (0: every stepper_feedback, 20 Hz); "
                           "robot_state_publisher looks up three parameters on the master for every message"),
)


@dataclass(frozen=True)
class WheelJointParams:
    steps_per_wheel_rev: float
    left_wheel_joint: str
    right_wheel_joint: str
    publish_rate: float = 10.0

    @property
    def names(self) -> Tuple[str, str]:
        return (self.left_wheel_joint, self.right_wheel_joint)

    @classmethod
    def from_params(cls, get: Callable, dims) -> "WheelJointParams":
        """``get(name, default)`` reads one private parameter; ``dims`` are the robot dimensions."""
        defaults = {"steps_per_wheel_rev": dims.drive.steps_per_wheel_rev}
        values = {name: get(name, defaults.get(name, default)) for name, default, _ in PARAMETERS}
        steps = values["steps_per_wheel_rev"]
        if isinstance(steps, bool) or not isinstance(steps, (int, float)) or not math.isfinite(steps) or not steps > 0:
            raise ParameterError(f"~steps_per_wheel_rev: must be a number > 0, got {steps!r}")
        for name in ("left_wheel_joint", "right_wheel_joint"):
            if not isinstance(values[name], str) or not values[name]:
                raise ParameterError(f"~{name}: must be a joint name, got {values[name]!r}")
        if values["left_wheel_joint"] == values["right_wheel_joint"]:
            raise ParameterError(f"~left_wheel_joint and ~right_wheel_joint: must differ, both are "
                                 f"{values['left_wheel_joint']!r}")
        rate = values["publish_rate"]
        if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) or rate < 0:
            raise ParameterError(f"~publish_rate: must be a number >= 0 [Hz], got {rate!r}")
        return cls(float(steps), values["left_wheel_joint"], values["right_wheel_joint"], float(rate))


@dataclass(frozen=True)
class WheelJointState:
    position: Tuple[float, float]  # left, right [rad] in [-pi, pi)
    velocity: Tuple[float, float]  # left, right [rad/s] from the last two counts (0 before)


class WheelJoints:
    """Wheel angles from the int32 step counters, across their wrap-around."""

    def __init__(self, params: WheelJointParams):
        self._params = params
        self._published_at: Optional[float] = None
        self._last: Optional[Tuple[int, int, float]] = None
        self._steps = [0.0, 0.0]      # steps into the current revolution, [0, U)
        self._velocity = (0.0, 0.0)

    def _angle(self, steps: float) -> float:
        # [0, U) -> [-pi, pi): the counter's zero is the wheel's zero angle
        turn = steps / self._params.steps_per_wheel_rev
        return 2.0 * math.pi * (turn - 1.0 if turn >= 0.5 else turn)

    def update(self, left_steps: int, right_steps: int, stamp: float) -> WheelJointState:
        """Feed one stepper_feedback (cumulative counts, stamp [s]); returns the joints' state."""
        revolution = self._params.steps_per_wheel_rev
        if self._last is None:
            self._steps = [math.fmod(float(left_steps), revolution) % revolution,
                           math.fmod(float(right_steps), revolution) % revolution]
        else:
            left0, right0, t0 = self._last
            deltas = (step_delta(left_steps, left0), step_delta(right_steps, right0))
            self._steps = [(s + d) % revolution for s, d in zip(self._steps, deltas)]
            dt = stamp - t0
            if dt > 0.0:
                rad_per_step = 2.0 * math.pi / revolution
                self._velocity = (deltas[0] * rad_per_step / dt, deltas[1] * rad_per_step / dt)
        self._last = (left_steps, right_steps, stamp)
        return self.state()

    def due(self, stamp: float) -> bool:
        """True if a joint_states message is due at ``stamp`` [s] under ``publish_rate`` (then it
        counts as published); a stamp that went back (a restarted clock) is always due."""
        rate = self._params.publish_rate
        last = self._published_at
        if rate > 0.0 and last is not None and 0.0 <= stamp - last < 1.0 / rate - 1e-9:
            return False
        self._published_at = stamp
        return True

    def state(self) -> WheelJointState:
        return WheelJointState((self._angle(self._steps[0]), self._angle(self._steps[1])), self._velocity)
