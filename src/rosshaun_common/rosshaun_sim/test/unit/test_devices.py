"""Device plumbing: registry, baud-rate pacing on sim time, bytes through a real pty."""
import os
import select

import pytest

from rosshaun_sim.devices import (DeviceError, MemoryPort, SerialDevice, create_device, device_class,
                                  register_device, start_device)
from rosshaun_sim.simulation import Simulation
from rosshaun_sim.world import load_world


@register_device("test_echo")
class Echo(SerialDevice):
    baudrate = 9600

    def __init__(self, sim, prefix=b"", **options):
        super().__init__(sim, **options)
        self.prefix = prefix
        self.updates = 0

    def on_receive(self, data, now):
        self.send(self.prefix + data)

    def update(self, now):
        self.updates += 1


@pytest.fixture
def sim():
    return Simulation(load_world("small_lawn"), seed=0)


def test_registry_finds_registered_devices_and_names_missing_ones(sim):
    assert device_class("test_echo") is Echo
    with pytest.raises(DeviceError, match="no device emulator named 'warp_drive'"):
        device_class("warp_drive")
    with pytest.raises(TypeError):
        register_device("bad")(object)


def test_bytes_leave_at_the_baud_rate_on_sim_time(sim):
    device = create_device("test_echo", sim, prefix=b">")
    port = MemoryPort()
    device.attach(port)
    sim.add_device(device)
    port.host_write(b"x" * 999)
    sim.run_for(0.5)  # 9600 baud = 960 bytes/s: 480 bytes in 0.5 s
    got = port.host_read()
    assert got.startswith(b">x")
    assert abs(len(got) - 480) <= 12
    assert device.pending == 1000 - len(got)
    sim.run_for(1.0)
    assert len(got) + len(port.host_read()) == 1000
    assert device.updates == 150


def test_a_driver_talks_to_the_device_through_a_pty(sim, tmp_path):
    link = str(tmp_path / "ttyUSB0")
    device = start_device("test_echo", sim, link=link, prefix=b"echo:")
    try:
        assert os.path.realpath(link) == device.port.path
        fd = os.open(link, os.O_RDWR | os.O_NOCTTY)
        try:
            os.write(fd, b"hello\n")
            received = b""
            for _ in range(500):  # steps of sim time until the answer is through; select waits
                sim.step()
                ready, _, _ = select.select([fd], [], [], 0.01)
                if ready:
                    received += os.read(fd, 100)
                if received.endswith(b"\n"):
                    break
            assert received == b"echo:hello\n"
        finally:
            os.close(fd)
    finally:
        device.close()
    assert not os.path.lexists(link)
