"""The Nano sketch builds for the ATmega328P with arduino-mk and agrees with the host's protocol."""
import os
import re
import shutil
import subprocess

import pytest

from three_sd_lidar import protocol

SKETCH_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SKETCH = os.path.join(SKETCH_DIR, "nano_lidar.ino")


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    objdir = tmp_path_factory.mktemp("build-nano")
    result = subprocess.run(["make", "-C", SKETCH_DIR, f"OBJDIR={objdir}"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert result.returncode == 0, "arduino-mk build failed:\n" + result.stdout[-4000:]
    return objdir, result.stdout


def test_builds_for_atmega328p_within_its_memory(build):
    objdir, _ = build
    hexes = [f for f in os.listdir(objdir) if f.endswith(".hex")]
    assert hexes, "no .hex produced"
    elf = os.path.join(objdir, hexes[0][:-4] + ".elf")
    header = subprocess.run(["avr-readelf", "-h", elf] if shutil.which("avr-readelf") else
                            ["readelf", "-h", elf], stdout=subprocess.PIPE, text=True).stdout
    assert "Atmel AVR" in header
    sizes = subprocess.run(["avr-size", "-A", elf], stdout=subprocess.PIPE, text=True).stdout
    section = {m.group(1): int(m.group(2)) for m in re.finditer(r"^\.(\w+)\s+(\d+)", sizes, re.M)}
    assert section["text"] + section.get("data", 0) <= 30720          # flash below the bootloader
    assert section.get("data", 0) + section.get("bss", 0) <= 2048 - 512  # leave RAM for the stack


def test_sketch_builds_without_warnings(build):
    _, output = build
    assert not re.search(r"nano_lidar\.ino:\d+:\d+: warning", output), output


def constant(name, source):
    match = re.search(rf"const \w+ {name} = (0x[0-9A-Fa-f]+|\d+);", source)
    assert match, f"{name} not found"
    return int(match.group(1), 0)


def test_firmware_constants_are_the_host_protocol_ones():
    header = open(os.path.join(SKETCH_DIR, "lidar_protocol.h")).read()
    assert bytes([constant("REQUEST_SYNC", header), constant("REQUEST_READ", header)]) == protocol.REQUEST
    assert bytes([constant("RESPONSE_SYNC_0", header), constant("RESPONSE_SYNC_1", header)]) == protocol.SYNC
    assert constant("MAX_ENTRIES", header) == protocol.MAX_ENTRIES
    assert constant("HEADER_SIZE", header) == protocol.HEADER_SIZE
    assert constant("ENTRY_SIZE", header) == protocol.ENTRY_SIZE
    # A full frame must fit the 64-byte serial TX buffer so that answering never blocks stepping.
    per_frame = constant("ENTRIES_PER_FRAME", open(SKETCH).read())
    assert protocol.HEADER_SIZE + per_frame * protocol.ENTRY_SIZE < 64
