"""SerialLink reopens a lost port and tells the bridge; SerialNodeConfig validates parameters."""
import pytest
import serial

from rosshaun_hw_iface.rosserial.config import SerialNodeConfig
from rosshaun_hw_iface.rosserial.loopback import ManualClock
from rosshaun_hw_iface.rosserial.serial_link import SerialLink


class RecordingBridge:
    def __init__(self):
        self.events = []

    def connected(self):
        self.events.append("connected")

    def disconnected(self):
        self.events.append("disconnected")

    def receive(self, data):
        self.events.append(data)

    def tick(self):
        pass


class FakePort:
    def __init__(self, chunks):
        self.chunks = list(chunks)
        self.written = b""
        self.closed = False

    @property
    def in_waiting(self):
        return 0

    def read(self, size):
        item = self.chunks.pop(0) if self.chunks else b""
        if isinstance(item, Exception):
            raise item
        return item

    def write(self, data):
        self.written += data

    def close(self):
        self.closed = True


def test_port_lost_and_back():
    clock = ManualClock(0.0)
    ports = [serial.SerialException("no such file"), FakePort([b"ab", serial.SerialException("device disconnected")]),
             serial.SerialException("no such file"), FakePort([b"cd"])]
    logs = []

    def open_port():
        item = ports.pop(0)
        if isinstance(item, Exception):
            raise item
        return item

    link = SerialLink("/dev/ttyX", 57600, open_port=open_port, log=logs.append, clock=clock, sleep=lambda s: None)
    bridge = RecordingBridge()
    link.step(bridge)                 # open fails
    assert not link.is_open and bridge.events == []
    link.step(bridge)                 # too early to retry
    assert len(ports) == 3
    clock.t = 0.25
    link.step(bridge)                 # opens
    first = link._port
    link.step(bridge)                 # reads b"ab"
    link.write(b"xyz")
    link.step(bridge)                 # read error: lost
    assert first.closed and first.written == b"xyz"
    with pytest.raises(OSError, match="not open"):
        link.write(b"x")
    clock.t = 0.5
    link.step(bridge)                 # open fails again
    clock.t = 0.75
    link.step(bridge)                 # back
    link.step(bridge)
    assert bridge.events == ["connected", b"ab", "disconnected", "connected", b"cd"]
    assert link.opened == 2
    assert sum("cannot open" in line for line in logs) == 2  # once per outage, not per retry


def test_config_defaults_and_validation():
    config = SerialNodeConfig.from_params(lambda name, default: default)
    assert (config.port, config.baud) == ("/dev/ttyACM0", 57600)
    assert config.bridge_config().sync_timeout == 15.0
    given = {"port": "/dev/ttyUSB0", "baud": 115200}
    assert SerialNodeConfig.from_params(lambda n, d: given.get(n, d)).baud == 115200
    for name, value in (("baud", 0), ("baud", "fast"), ("port", ""), ("frame_timeout", -1.0), ("sync_timeout", True)):
        with pytest.raises(ValueError, match=f"~{name}"):
            SerialNodeConfig.from_params(lambda n, d: value if n == name else d)
