"""Every parameter of the driver node: name, unit, default and meaning, in one place.

The package README's parameter table is written from :data:`PARAMETERS`. Sweep geometry
defaults come from rosshaun_description's robot.yaml (``turret``), never copied here.
"""
import math
from dataclasses import dataclass
from typing import Any, Callable

from rosshaun_description.dimensions import load_dimensions


class ConfigError(ValueError):
    """A parameter has a bad value; the message names it."""


@dataclass(frozen=True)
class Param:
    name: str
    default: Any
    unit: str
    meaning: str
    low: float = None
    high: float = None


_T = load_dimensions().turret

PARAMETERS = (
    Param("port", "/dev/ttyUSB1", "", "serial device of the Nano (the simulator's pty path in simulation)"),
    Param("baud", 115200, "baud", "serial speed; the firmware's BAUD", 1200, 2000000),
    Param("poll_period", 0.02, "s", "time between requests to the Nano", 0.002, 1.0),
    Param("read_timeout", 0.1, "s", "how long to wait for a response; after it a partial frame is dropped", 0.005, 2.0),
    Param("frame_id", "laser_link", "", "frame of the published scans (REP 105)"),
    Param("odom_frame", "odom", "", "fixed frame whose TF gives each ray's pose for motion compensation"),
    Param("sweep_min", _T.sweep_min, "rad", "angle of the first ray of a sweep (turret step 0)", -math.pi, math.pi),
    Param("sweep_max", _T.sweep_max, "rad", "last angle published; rays beyond it are dropped", -math.pi, math.pi),
    Param("step_angle", _T.step_angle, "rad", "turret step, 7.5 deg / 16 microsteps", 1e-4, 0.2),
    Param("ultrasonic_offset", _T.ultrasonic_offset, "rad", "left/right ultrasonic axis from the IR axis", 0.0, 1.5),
    Param("eps", 0.2, "m", "best_or_mean: an ultrasonic range within +/-eps of the IR range is blended", 0.0, 5.0),
    Param("weight", 0.7, "", "best_or_mean: weight of the IR range in the blend (1 - weight for ultrasound)", 0.0, 1.0),
    Param("ir_min_range", 0.4, "m", "below it the IR curve folds over and a nearer ultrasonic echo wins", 0.0, 2.0),
    Param("us_fill_max_range", 1.0, "m", "an ultrasonic echo fills a ray without IR value only below this range (beyond it, outdoors, it is a grass echo; 0 or more than us_max_range: the thesis, always)", 0.0, 10.0),
    Param("us_support_window", math.radians(1.0), "rad", "a range from ultrasound alone is kept only with a neighbour within this angle at a similar range (0: off, the thesis)", 0.0, 0.2),
    Param("us_support_tolerance", 0.1, "m", "largest range difference of the neighbour that supports an ultrasound-only range", 0.0, 2.0),
    Param("near_range_threshold", 0.8, "m", "near-range filter: a value below it surrounded by values above it is dropped", 0.0, 5.0),
    Param("near_range_window", math.radians(1.0), "rad", "near-range filter: half-width of the neighbourhood", 0.0, 0.2),
    Param("interpolation_max_steps", 10, "steps", "longest distance between two valid rays whose gap is interpolated", 1, 100),
    Param("range_min", 0.02, "m", "LaserScan range_min", 0.0, 10.0),
    Param("range_max", 5.5, "m", "LaserScan range_max; the Sharp sensor's limit", 0.1, 100.0),
    Param("us_field_of_view", math.radians(15.0), "rad", "ultrasonic cone for sensor_msgs/Range", 0.0, math.pi),
    Param("us_min_range", 0.02, "m", "sensor_msgs/Range min_range of the ultrasonic sensors", 0.0, 10.0),
    Param("us_max_range", 1.5, "m", "sensor_msgs/Range max_range of the ultrasonic sensors", 0.05, 10.0),
    Param("motion_compensation", True, "", "re-project every ray to the pose at the scan's stamp using odom TF"),
    Param("partial_sectors", True, "", "also publish each sector of a sweep on scan_sector as soon as it is complete"),
    Param("sector_width", math.radians(44.0), "rad", "angular width of a published partial sector", 0.05, 2 * math.pi),
)


@dataclass(frozen=True)
class DriverConfig:
    port: str
    baud: int
    poll_period: float
    read_timeout: float
    frame_id: str
    odom_frame: str
    sweep_min: float
    sweep_max: float
    step_angle: float
    ultrasonic_offset: float
    eps: float
    weight: float
    ir_min_range: float
    us_fill_max_range: float
    us_support_window: float
    us_support_tolerance: float
    near_range_threshold: float
    near_range_window: float
    interpolation_max_steps: int
    range_min: float
    range_max: float
    us_field_of_view: float
    us_min_range: float
    us_max_range: float
    motion_compensation: bool
    partial_sectors: bool
    sector_width: float

    @classmethod
    def from_params(cls, get: Callable[[str, Any], Any]) -> "DriverConfig":
        """Build from a getter ``get(name, default)`` (e.g. ``rospy.get_param('~' + name, d)``)."""
        values = {}
        for p in PARAMETERS:
            raw = get(p.name, p.default)
            kind = type(p.default)
            try:
                if kind is bool:
                    if not isinstance(raw, bool):
                        raise TypeError
                    value = raw
                elif kind is int:
                    if isinstance(raw, bool) or int(raw) != raw:
                        raise TypeError
                    value = int(raw)
                else:
                    value = kind(raw)
            except (TypeError, ValueError):
                raise ConfigError(f"parameter ~{p.name}: expected {kind.__name__}, got {raw!r}")
            if p.low is not None and not p.low <= value <= p.high:
                raise ConfigError(f"parameter ~{p.name}: {value!r} is outside {p.low}..{p.high} {p.unit}")
            values[p.name] = value
        config = cls(**values)
        if config.sweep_max <= config.sweep_min:
            raise ConfigError("parameter ~sweep_max must be greater than ~sweep_min")
        if config.range_max <= config.range_min:
            raise ConfigError("parameter ~range_max must be greater than ~range_min")
        return config

    @classmethod
    def defaults(cls) -> "DriverConfig":
        return cls.from_params(lambda name, default: default)

    @property
    def ray_count(self) -> int:
        """Rays from sweep_min to sweep_max inclusive, one per turret step."""
        return int(math.floor((self.sweep_max - self.sweep_min) / self.step_angle + 1e-9)) + 1

    @property
    def near_range_window_steps(self) -> int:
        return int(round(self.near_range_window / self.step_angle))

    @property
    def us_support_window_steps(self) -> int:
        return int(round(self.us_support_window / self.step_angle))

    @property
    def us_fill_limit(self) -> float:
        """us_fill_max_range as the filter takes it: 0 means no limit."""
        return self.us_fill_max_range if self.us_fill_max_range > 0 else math.inf

    @property
    def sector_steps(self) -> int:
        return max(1, int(round(self.sector_width / self.step_angle)))


def parameter_table() -> str:
    """The README's markdown table of the driver's parameters."""
    rows = ["| parameter | default | unit | meaning |", "|---|---|---|---|"]
    for p in PARAMETERS:
        default = f"{p.default:.6g}" if isinstance(p.default, float) else repr(p.default) if isinstance(p.default, str) else str(p.default).lower()
        rows.append(f"| `~{p.name}` | {default} | {p.unit} | {p.meaning} |")
    return "\n".join(rows)
