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
    assert match, f"{name} not found in the sketch"
    return int(match.group(1), 0)


def test_sketch_speaks_the_host_protocol():
    source = open(SKETCH).read()
    assert bytes([constant("REQUEST_SYNC", source), constant("REQUEST_READ", source)]) == protocol.REQUEST
    assert bytes([constant("RESPONSE_SYNC_0", source), constant("RESPONSE_SYNC_1", source)]) == protocol.SYNC
    assert constant("MAX_ENTRIES", source) == protocol.MAX_ENTRIES
    assert constant("ENTRIES_PER_FRAME", source) <= protocol.MAX_ENTRIES
    assert f"uint8_t header[{protocol.HEADER_SIZE}]" in source
    assert f"uint8_t payload[{protocol.ENTRY_SIZE}]" in source
    # The CRC: CCITT-FALSE is avr-libc's xmodem update started from 0xFFFF.
    assert "uint16_t crc = 0xFFFF;" in source and "_crc_xmodem_update" in source
