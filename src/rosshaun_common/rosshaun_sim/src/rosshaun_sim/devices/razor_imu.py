"""The emulated Razor 9DOF IMU: the Razor AHRS firmware's text output on a pseudo-terminal.

It writes ``#YPRAG=yaw,pitch,roll,ax,ay,az,gx,gy,gz`` lines at 50 Hz (the firmware's 20 ms output
interval) from the simulation's IMU model (``sim.sensors.imu_reading()``: gyro bias and noise, the
on-board DCM yaw with drift and, when switched on, the thesis's yaw jumps), in the board's frame
(x forward, y right, z down; degrees, raw accelerometer counts at 256 per g, gyro in rad/s). It
answers the firmware's ``#o0`` / ``#o1`` (stop / start streaming); other commands are ignored.
``garble_probability`` puts line noise into that fraction of lines, to exercise the driver's
resync. The driver (``rosshaun_hw_iface.razor``) opens the pty; it is the registered device
``razor_imu`` (57600 baud, the Razor AHRS default): ``start_device("razor_imu", sim, link=...)``.
"""
import math

from rosshaun_hw_iface.razor import format_line

from . import register_device
from .base import SerialDevice

OUTPUT_PERIOD = 0.02          # [s] Razor AHRS output interval
COUNTS_PER_G = 256.0
GRAVITY = 9.80665


def board_line(reading) -> bytes:
    """The firmware's line for a simulated reading (REP 103 imu_link -> the board's z-down frame)."""
    gx, gy, gz = reading.gyro
    ax, ay, az = reading.accel
    per_count = GRAVITY / COUNTS_PER_G
    return format_line(-math.degrees(reading.yaw), -math.degrees(reading.pitch), math.degrees(reading.roll),
                       (ax / per_count, -ay / per_count, -az / per_count), (gx, -gy, -gz))


@register_device("razor_imu")
class EmulatedRazor(SerialDevice):
    baudrate = 57600

    def __init__(self, sim, garble_probability=0.0, **options):
        super().__init__(sim, **options)
        self.garble_probability = float(garble_probability)
        self.streaming = True
        self.lines = 0
        self._next = 0.0
        self._commands = b""

    @property
    def port_path(self) -> str:
        return self.port.path

    def on_receive(self, data, now):
        self._commands = (self._commands + data)[-64:]
        while b"#o" in self._commands:
            i = self._commands.index(b"#o")
            if len(self._commands) < i + 3:
                break
            flag = self._commands[i + 2:i + 3]
            if flag in (b"0", b"1"):
                self.streaming = flag == b"1"
            self._commands = self._commands[i + 3:]

    def update(self, time):
        if time < self._next:
            return
        self._next = time + OUTPUT_PERIOD
        if not self.streaming:
            return
        line = board_line(self.sim.sensors.imu_reading())
        if self.garble_probability > 0 and self.sim.rng.random() < self.garble_probability:
            cut = int(self.sim.rng.integers(1, len(line)))
            line = line[:cut] + bytes(self.sim.rng.integers(0, 256, 5).astype("uint8")) + line[cut:]
        self.send(line)
        self.lines += 1
