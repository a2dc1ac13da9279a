"""The firmware's protocol and conversion code, compiled for the host, against the Python side."""
import os
import subprocess

import pytest
from hypothesis import given, settings, strategies as st

from three_sd_lidar import protocol
from three_sd_lidar.sharp import SharpEquation

HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope="module")
def firmware(tmp_path_factory):
    exe = tmp_path_factory.mktemp("host") / "host_protocol"
    build = subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-O1",
                            os.path.join(HERE, "host_protocol.cpp"), "-o", str(exe)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert build.returncode == 0, build.stdout
    proc = subprocess.Popen([str(exe)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def ask(line):
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
        return proc.stdout.readline().strip()

    yield ask
    proc.stdin.close()
    proc.wait()


mm = st.integers(0, 0xFFFF)


@st.composite
def frames(draw):
    n = draw(st.integers(0, protocol.MAX_ENTRIES))
    entries = [draw(st.tuples(mm, mm, mm)) for _ in range(n)]
    return (draw(st.integers(0, 255)), draw(st.integers(max(n - 1, 0), 0xFFFF)), draw(mm), draw(mm),
            draw(mm), entries)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(frames())
def test_firmware_frames_are_byte_identical_to_the_host_codec(firmware, frame):
    sweep, position, max_position, step_us, age, entries = frame
    line = " ".join(str(v) for v in (sweep, position, max_position, step_us, age, len(entries)))
    line += "".join(f" {a} {b} {c}" for a, b, c in entries)
    expected = protocol.encode_frame(protocol.Frame(
        sweep, position, max_position, step_us, age,
        tuple(protocol.Entry(a / 1000, b / 1000, c / 1000) for a, b, c in entries)))
    assert bytes.fromhex(firmware("frame " + line)) == expected


@pytest.mark.parametrize("voltage", [0.9, 1.0007, 1.2, 1.5132, 2.0, 2.6407, 2.99, 3.0, 3.2])
def test_firmware_sharp_conversion_matches_the_equation(firmware, voltage):
    eq = SharpEquation()
    got = int(firmware(f"sharp {voltage} {eq.slope} {eq.offset} {eq.max_voltage}"))
    assert got == pytest.approx(eq.distance_cm(voltage) * 10.0, abs=1.0)


def test_firmware_echo_conversion(firmware):
    assert firmware("echo 0 6494") == "0"          # no echo
    assert firmware("echo 7000 6494") == "0"       # beyond the two-step window
    assert int(firmware("echo 5831 6494")) == pytest.approx(1000, abs=1)  # 1 m


def test_firmware_request_parser(firmware):
    assert firmware("requests 165 82") == "1"
    assert firmware("requests 82 165 0 82 165 165 82 165 82") == "2"
