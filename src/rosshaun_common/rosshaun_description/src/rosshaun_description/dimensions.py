"""Rosshaun's dimensions, loaded and validated from ``config/robot.yaml``.

Every package that needs a length of the robot (the URDF, the simulator, odometry, the planners'
cut width, the costmap footprint) reads it from here, so there is one place to change it::

    >>> dims = load_dimensions()
    >>> round(dims.drive.wheel_radius, 4)
    0.0975
"""
import math
import os
from dataclasses import dataclass, fields
from typing import Dict

import yaml

_SOURCE_TREE_PATH = os.path.join(os.path.dirname(__file__), "..", "..", "config", "robot.yaml")

SRF02_NAMES = ("left_front", "left_middle_front", "right_middle_front", "right_front")


class DimensionsError(ValueError):
    """A robot dimensions file is missing, malformed or has a bad value (file and field named)."""


@dataclass(frozen=True)
class Drive:
    wheel_radius: float
    wheel_width: float
    wheel_separation: float
    motor_steps_per_rev: int
    microsteps: int
    gear_ratio: float
    max_wheel_speed: float

    @property
    def steps_per_wheel_rev(self) -> float:
        """U = S * M * delta, microsteps per wheel revolution (thesis eq. 4.8)."""
        return self.motor_steps_per_rev * self.microsteps * self.gear_ratio

    @property
    def metres_per_step(self) -> float:
        """Distance a wheel rolls for one microstep."""
        return 2.0 * math.pi * self.wheel_radius / self.steps_per_wheel_rev


@dataclass(frozen=True)
class Chassis:
    length: float
    width: float
    height: float
    x: float
    ground_clearance: float


@dataclass(frozen=True)
class Caster:
    radius: float
    x: float


@dataclass(frozen=True)
class Turret:
    x: float
    y: float
    height_above_ground: float
    radius: float
    sweep_min: float
    sweep_max: float
    step_angle: float
    ultrasonic_offset: float


@dataclass(frozen=True)
class Imu:
    x: float
    y: float
    z: float


@dataclass(frozen=True)
class Bumper:
    x: float
    width: float
    height_above_ground: float


@dataclass(frozen=True)
class SrfSensor:
    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class Srf02:
    height_above_ground: float
    field_of_view: float
    min_range: float
    max_range: float
    sensors: Dict[str, SrfSensor]


@dataclass(frozen=True)
class Cutter:
    diameter: float
    x: float
    y: float
    height_above_ground: float


@dataclass(frozen=True)
class RobotDimensions:
    drive: Drive
    chassis: Chassis
    caster: Caster
    turret: Turret
    imu: Imu
    bumper: Bumper
    srf02: Srf02
    cutter: Cutter

    @property
    def axle_height(self) -> float:
        """base_link's height above the ground (base_footprint): the drive wheel radius."""
        return self.drive.wheel_radius


# Fields that must be strictly positive; all others only need to be finite numbers.
_POSITIVE = {
    "drive": {"wheel_radius", "wheel_width", "wheel_separation", "motor_steps_per_rev", "microsteps",
              "gear_ratio", "max_wheel_speed"},
    "chassis": {"length", "width", "height"},
    "caster": {"radius"},
    "turret": {"height_above_ground", "radius", "step_angle"},
    "bumper": {"width", "height_above_ground"},
    "srf02": {"height_above_ground", "field_of_view", "min_range", "max_range"},
    "cutter": {"diameter"},
}


def _number(value, where, positive, integer=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise DimensionsError(f"{where}: expected a finite number, got {value!r}")
    if integer and int(value) != value:
        raise DimensionsError(f"{where}: expected a whole number, got {value!r}")
    if positive and value <= 0:
        raise DimensionsError(f"{where}: must be > 0, got {value!r}")
    return int(value) if integer else float(value)


def _section(cls, data, where, positive=frozenset()):
    if not isinstance(data, dict):
        raise DimensionsError(f"{where}: expected a mapping, got {type(data).__name__}")
    names = {f.name for f in fields(cls)}
    unknown = set(data) - names
    if unknown:
        raise DimensionsError(f"{where}: unknown field(s) {', '.join(sorted(unknown))}")
    values = {}
    for f in fields(cls):
        if f.name not in data:
            raise DimensionsError(f"{where}.{f.name}: missing")
        if f.type in (float, int):
            values[f.name] = _number(data[f.name], f"{where}.{f.name}", f.name in positive, f.type is int)
    return values


def parse_dimensions(data, source="<dict>") -> RobotDimensions:
    """Build RobotDimensions from a parsed YAML mapping; errors name ``source`` and the field."""
    if not isinstance(data, dict):
        raise DimensionsError(f"{source}: expected a mapping at the top level")
    simple = {"drive": Drive, "chassis": Chassis, "caster": Caster, "turret": Turret, "imu": Imu,
              "bumper": Bumper, "cutter": Cutter}
    missing = (set(simple) | {"srf02"}) - set(data)
    if missing:
        raise DimensionsError(f"{source}: missing section(s) {', '.join(sorted(missing))}")
    parts = {}
    for name, cls in simple.items():
        parts[name] = cls(**_section(cls, data[name], f"{source}: {name}", _POSITIVE.get(name, ())))
    srf = data["srf02"]
    if not isinstance(srf, dict) or not isinstance(srf.get("sensors"), dict):
        raise DimensionsError(f"{source}: srf02.sensors: expected a mapping of sensor name to pose")
    if set(srf["sensors"]) != set(SRF02_NAMES):
        raise DimensionsError(f"{source}: srf02.sensors: expected exactly {', '.join(SRF02_NAMES)}")
    sensors = {name: SrfSensor(**_section(SrfSensor, srf["sensors"][name], f"{source}: srf02.sensors.{name}"))
               for name in SRF02_NAMES}
    scalars = {k: v for k, v in srf.items() if k != "sensors"}
    scalars["sensors"] = None
    values = _section(Srf02, scalars, f"{source}: srf02", _POSITIVE["srf02"])
    parts["srf02"] = Srf02(sensors=sensors, **values)
    dims = RobotDimensions(**parts)
    if dims.turret.sweep_min >= dims.turret.sweep_max:
        raise DimensionsError(f"{source}: turret.sweep_min must be below turret.sweep_max")
    if dims.srf02.min_range >= dims.srf02.max_range:
        raise DimensionsError(f"{source}: srf02.min_range must be below srf02.max_range")
    return dims


def default_path() -> str:
    """This package's ``config/robot.yaml``, from the source tree or, when installed, via rospkg."""
    if os.path.exists(_SOURCE_TREE_PATH):
        return os.path.normpath(_SOURCE_TREE_PATH)
    import rospkg  # only needed in an install space

    return os.path.join(rospkg.RosPack().get_path("rosshaun_description"), "config", "robot.yaml")


def load_dimensions(path: str = None) -> RobotDimensions:
    """Load and validate a dimensions file (default: this package's ``config/robot.yaml``)."""
    path = os.path.normpath(path or default_path())
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise DimensionsError(f"{path}: cannot read: {e.strerror}") from e
    except yaml.YAMLError as e:
        raise DimensionsError(f"{path}: not valid YAML: {e}") from e
    return parse_dimensions(data, path)
