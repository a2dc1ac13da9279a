"""Razor 9DOF IMU (Razor AHRS firmware) text output: parser and conversion to REP 103, ROS-free.

The driver puts the firmware in its "angles, accelerometer and gyro" text mode (``#ox``) and
continuous streaming (``#o1``); the firmware then sends one line per sample::

    #YPRAG=<yaw>,<pitch>,<roll>,<ax>,<ay>,<az>,<gx>,<gy>,<gz>\\r\\n

yaw, pitch, roll in degrees (DCM fusion on the board), acceleration in raw counts (256 per g),
angular velocity in rad/s, all in the board's frame: x forward, y right, z down. Lying flat and
still it reads az = -256 (specific force points up). imu_link is x forward, y left, z up, so y and
z change sign, and so do pitch and yaw.

    >>> parser = RazorParser(RazorParams.from_params(lambda name, default: default))
    >>> [round(s.angular_velocity[2], 3) for s in parser.feed(b"#YPRAG=10,0,0,0,0,-256,0,0,-0.5\\r\\n")]
    [0.5]

Garbled lines (noise on the line, a partial line after opening the port) are counted and skipped;
parsing resynchronises on the next ``#YPRAG=``.
"""
import math
from dataclasses import dataclass
from typing import Callable, List, Tuple

HEADER = b"#YPRAG="
START_COMMANDS = b"#ox#o1"  # output angles + accel + gyro as text, stream continuously
MAX_LINE = 200              # a longer run without a newline is garbage

PARAMETERS = (
    ("port", "/dev/ttyUSB1", "serial device of the Razor board"),
    ("baud", 57600, "baud rate of the Razor AHRS firmware"),
    ("frame_id", "imu_link", "frame of the Imu messages (REP 105: fixed to base_link)"),
    ("accel_factor", 9.806 / 256.0, "m/s^2 per raw accelerometer count (256 counts per g)"),
    ("yaw_calibration", 0.0, "added to the reported yaw [deg] (heading of the board's x axis)"),
    ("gyro_offset", [0.0, 0.0, 0.0], "gyro bias subtracted in imu_link axes [rad/s]"),
    ("orientation_covariance", [0.0025, 0.0025, 0.0025], "diagonal of the orientation covariance [rad^2]"),
    ("angular_velocity_covariance", [0.02, 0.02, 0.02], "diagonal of the angular velocity covariance [(rad/s)^2]"),
    ("linear_acceleration_covariance", [0.04, 0.04, 0.04], "diagonal of the acceleration covariance [(m/s^2)^2]"),
)


class ParameterError(ValueError):
    """A driver parameter is out of range (the parameter is named)."""


def _vector(get, name, default, nonneg):
    value = get(name, default)
    if not isinstance(value, (list, tuple)) or len(value) != 3 or any(
            isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (nonneg and v < 0)
            for v in value):
        raise ParameterError(f"~{name}: must be a list of 3 {'numbers >= 0' if nonneg else 'numbers'}, got {value!r}")
    return tuple(float(v) for v in value)


@dataclass(frozen=True)
class RazorParams:
    port: str
    baud: int
    frame_id: str
    accel_factor: float
    yaw_calibration: float  # [deg]
    gyro_offset: Tuple[float, float, float]
    orientation_covariance: Tuple[float, float, float]
    angular_velocity_covariance: Tuple[float, float, float]
    linear_acceleration_covariance: Tuple[float, float, float]

    @classmethod
    def from_params(cls, get: Callable) -> "RazorParams":
        defaults = {name: default for name, default, _ in PARAMETERS}
        baud = get("baud", defaults["baud"])
        if isinstance(baud, bool) or not isinstance(baud, int) or baud <= 0:
            raise ParameterError(f"~baud: must be a positive integer, got {baud!r}")
        factor = get("accel_factor", defaults["accel_factor"])
        if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not factor > 0:
            raise ParameterError(f"~accel_factor: must be > 0, got {factor!r}")
        yaw = get("yaw_calibration", defaults["yaw_calibration"])
        if isinstance(yaw, bool) or not isinstance(yaw, (int, float)) or not math.isfinite(yaw):
            raise ParameterError(f"~yaw_calibration: must be a number of degrees, got {yaw!r}")
        frame = get("frame_id", defaults["frame_id"])
        if not isinstance(frame, str) or not frame:
            raise ParameterError(f"~frame_id: must be a frame name, got {frame!r}")
        return cls(
            port=str(get("port", defaults["port"])), baud=baud, frame_id=frame, accel_factor=float(factor),
            yaw_calibration=float(yaw), gyro_offset=_vector(get, "gyro_offset", defaults["gyro_offset"], False),
            orientation_covariance=_vector(get, "orientation_covariance", defaults["orientation_covariance"], True),
            angular_velocity_covariance=_vector(get, "angular_velocity_covariance",
                                                defaults["angular_velocity_covariance"], True),
            linear_acceleration_covariance=_vector(get, "linear_acceleration_covariance",
                                                   defaults["linear_acceleration_covariance"], True),
        )


@dataclass(frozen=True)
class ImuSample:
    """One sample in imu_link (REP 103): orientation as (x, y, z, w), vectors as (x, y, z)."""

    orientation: Tuple[float, float, float, float]
    angular_velocity: Tuple[float, float, float]
    linear_acceleration: Tuple[float, float, float]
    yaw: float  # [rad], the heading the orientation holds, for diagnostics and tests


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> Tuple[float, float, float, float]:
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def format_line(yaw_deg, pitch_deg, roll_deg, accel_counts, gyro) -> bytes:
    """The firmware's line for the given board-frame values (used by the emulated Razor)."""
    values = [yaw_deg, pitch_deg, roll_deg, *accel_counts, *gyro]
    return HEADER + ",".join(f"{v:.2f}" if i < 6 else f"{v:.4f}" for i, v in enumerate(values)).encode() + b"\r\n"


class RazorParser:
    """Bytes in, ImuSamples out; counts ``garbled`` lines and ``samples``."""

    def __init__(self, params: RazorParams):
        self._params = params
        self._buffer = b""
        self.garbled = 0
        self.samples = 0

    def feed(self, data: bytes) -> List[ImuSample]:
        self._buffer += data
        out = []
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                if len(self._buffer) > MAX_LINE:
                    self.garbled += 1
                    # Keep a header that may have started at the end of the junk.
                    start = self._buffer.rfind(b"#")
                    self._buffer = self._buffer[start:] if start >= 0 and len(self._buffer) - start <= MAX_LINE else b""
                break
            line, self._buffer = self._buffer[:end], self._buffer[end + 1:]
            sample = self._parse(line.rstrip(b"\r"))
            if sample is not None:
                out.append(sample)
        return out

    def _parse(self, line: bytes):
        if not line:
            return None
        start = line.rfind(HEADER)
        if start < 0:
            self.garbled += 1
            return None
        if start > 0:
            self.garbled += 1  # junk before the header: count it, keep the sample after it
        try:
            values = [float(v) for v in line[start + len(HEADER):].split(b",")]
        except ValueError:
            self.garbled += 1
            return None
        if len(values) != 9 or not all(math.isfinite(v) for v in values):
            self.garbled += 1
            return None
        self.samples += 1
        return self.convert(values)

    def convert(self, values) -> ImuSample:
        p = self._params
        yaw_deg, pitch_deg, roll_deg, ax, ay, az, gx, gy, gz = values
        # Board frame (x fwd, y right, z down) -> imu_link (x fwd, y left, z up).
        yaw = math.radians(-yaw_deg + p.yaw_calibration)
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        pitch = math.radians(-pitch_deg)
        roll = math.radians(roll_deg)
        f = p.accel_factor
        accel = (ax * f, -ay * f, -az * f)
        gyro = (gx - p.gyro_offset[0], -gy - p.gyro_offset[1], -gz - p.gyro_offset[2])
        return ImuSample(quaternion_from_rpy(roll, pitch, yaw), gyro, accel, yaw)
