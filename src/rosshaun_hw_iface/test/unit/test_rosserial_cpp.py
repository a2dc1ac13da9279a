"""The firmware's C++ ros_lib, generated and built with g++ on the host, against the Python side
over a pty: the same frame vectors both ways, then a full device through the Python bridge."""
import json
import os
import random
import re
import struct
import subprocess
import threading
import time

import pytest
import roslib.message
import rospkg
from rosshaun_msgs.srv import MowerStateRequest, MowerStateResponse
from std_msgs.msg import String

from rosshaun_hw_iface.rosserial import protocol
from rosshaun_hw_iface.rosserial.bridge import Bridge, serialize
from rosshaun_hw_iface.rosserial.client import PtyPort
from rosshaun_hw_iface.rosserial.generator import FIRMWARE_TYPES, generate
from rosshaun_hw_iface.rosserial.loopback import RecordingRos
from rosshaun_hw_iface.rosserial.typespec import TypeLoader

HERE = os.path.dirname(os.path.abspath(__file__))
ROS_LIB = os.path.normpath(os.path.join(rospkg.RosPack().get_path("rosshaun_hw_iface"), "..", "..", "firmware", "ros_lib"))
VECTORS = json.load(open(os.path.join(HERE, "..", "data", "rosserial_vectors.json")))["vectors"]
GENEROUS = 60.0  # [s]
# The host builds run under sanitizers: an out-of-bounds access or undefined behaviour fails the test.
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all"]


def wait_for(condition, timeout=GENEROUS):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.01)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("ros_lib")
    headers = generate(str(out / "include"))
    binary = out / "host_device"
    subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-g", *SANITIZE, "-I", ROS_LIB,
                    "-I", str(out / "include"), os.path.join(ROS_LIB, "host", "host_device.cpp"), "-o", str(binary)],
                   check=True)
    return headers, str(binary), out


def test_every_generated_header_compiles(built):
    headers, _, out = built
    unit = out / "all_headers.cpp"
    unit.write_text("".join(f'#include "{os.path.relpath(p, out / "include")}"\n' for p in sorted(headers.values()))
                    + "int main() { return 0; }\n")
    subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-I", ROS_LIB,
                    "-I", str(out / "include"), str(unit)], check=True)


def test_generated_md5s_agree_with_genmsg_and_python(built):
    headers, _, _ = built
    loader = TypeLoader()
    assert {"std_msgs/Header", "geometry_msgs/Vector3", "rosserial_msgs/TopicInfo", "rosshaun_msgs/Status",
            "rosshaun_msgs/MowerState", "sensor_msgs/Imu"} <= set(headers)
    for type_name, path in headers.items():
        md5s = re.findall(r'getMD5\(\) const \{ return "([0-9a-f]{32})"; \}', open(path).read())
        if loader.is_service(type_name):
            srv = loader.service(type_name)
            python = roslib.message.get_service_class(type_name)
            assert md5s == [loader.md5(srv.request), loader.md5(srv.response)]
            assert md5s == [python._request_class._md5sum, python._response_class._md5sum]
        else:
            assert md5s == [loader.md5(loader.message(type_name))]
            assert md5s == [roslib.message.get_message_class(type_name)._md5sum], type_name


def test_generation_writes_nothing_new_when_unchanged(built):
    headers, _, out = built
    before = {p: os.stat(p).st_mtime_ns for p in headers.values()}
    generate(str(out / "include"), FIRMWARE_TYPES)
    assert {p: os.stat(p).st_mtime_ns for p in headers.values()} == before


def read_until(port, predicate, timeout=GENEROUS):
    data = b""
    deadline = time.monotonic() + timeout
    while not predicate(data):
        assert time.monotonic() < deadline, f"only got {data.hex()}"
        data += port.read(0.1)
    return data


def test_cpp_codec_echoes_the_vectors_byte_exact(built):
    _, binary, _ = built
    pty = PtyPort()
    proc = subprocess.Popen([binary, "codec-echo", pty.slave_path])
    try:
        expected = b"".join(bytes.fromhex(v["frame"]) for v in VECTORS)
        noise = b"\x00\x13\xfe"  # no sync flag: the C++ decoder skips it
        pty.write(noise.join(bytes.fromhex(v["frame"]) for v in VECTORS))
        echoed = read_until(pty, lambda d: len(d) >= len(expected))
        assert echoed == expected
        decoded = protocol.FrameDecoder().feed(echoed)
        assert decoded == [protocol.Frame(v["topic_id"], bytes.fromhex(v["payload"])) for v in VECTORS]
    finally:
        pty.close()
        assert proc.wait(timeout=GENEROUS) == 0


def test_cpp_decoder_drops_bad_frames_and_keeps_good_ones(built):
    _, binary, _ = built
    pty = PtyPort()
    proc = subprocess.Popen([binary, "codec-echo", pty.slave_path])
    try:
        good = protocol.encode_frame(125, b"kept")
        flipped = bytearray(protocol.encode_frame(125, b"lost"))
        flipped[9] ^= 0x10
        pty.write(bytes(flipped) + good)
        echoed = read_until(pty, lambda d: len(d) >= len(good))
        assert echoed == good
    finally:
        pty.close()
        proc.wait(timeout=GENEROUS)


def test_cpp_decoder_survives_garbage(built):
    _, binary, _ = built
    rng = random.Random(11)
    garbage = bytearray(rng.randbytes(20000))
    for _ in range(300):  # plenty of sync flags and plausible headers in the noise
        i = rng.randrange(len(garbage) - 5)
        garbage[i:i + 5] = b"\xff\xfe" + bytes(rng.randbytes(3))
    good = protocol.encode_frame(125, b"after the noise")
    pty = PtyPort()
    proc = subprocess.Popen([binary, "codec-echo", pty.slave_path])
    try:
        os.set_blocking(pty.fd, True)  # more than a pty buffers: wait for the reader instead of dropping
        pty.write(bytes(garbage) + bytes(1100) + good)  # zeros past the 1024-byte buffer end any frame begun
        echoed = read_until(pty, lambda d: d.endswith(good))
        decoder = protocol.FrameDecoder()
        frames = decoder.feed(echoed)
        assert frames[-1] == protocol.Frame(125, b"after the noise")
        assert decoder.stats.bad_frames == 0 and decoder.stats.skipped_bytes == 0  # only whole frames came back
    finally:
        pty.close()
        assert proc.wait(timeout=GENEROUS) == 0


def test_cpp_device_through_the_python_bridge(built):
    _, binary, _ = built
    pty = PtyPort()
    ros = RecordingRos()
    ros.params.update(device_gain=2.5, device_steps=[3200, -5], device_flag=True)
    ros.proxies["host_mower_state"] = lambda req: MowerStateResponse(accepted=req.estop, state=req.mask, message="host")
    bridge = Bridge(ros, pty.write, time.monotonic)
    running = True

    def pump():
        while running:
            try:
                data = pty.read(0.02)
            except OSError:
                return
            if data:
                bridge.receive(data)
            bridge.tick()

    proc = subprocess.Popen([binary, "device", pty.slave_path])
    reader = threading.Thread(target=pump, daemon=True)
    reader.start()
    try:
        bridge.connected()
        wait_for(lambda: ros.published.get("chatter"))
        assert ros.published["chatter"][0].data.startswith("hello ")
        assert bridge.refused == {} and bridge.synced
        wait_for(lambda: (1, "gain 2.50") in ros.logs)
        wait_for(lambda: (1, "steps 3200 -5 flag 1 (ok)") in ros.logs)
        wait_for(lambda: (1, "host answered 1 8 host") in ros.logs)  # the device's service client

        wait_for(lambda: "echo_in" in ros.subscribers)
        ros.subscribers["echo_in"](String(data="ping"))
        wait_for(lambda: ros.published.get("echo_out"))
        assert ros.published["echo_out"] == [String(data="echo: ping")]
        # A String whose length field claims 2 GB (a corruption the checksum missed) is cut to its
        # payload; the device (built with sanitizers) survives and keeps serving.
        bridge.send(protocol.FIRST_USER_TOPIC_ID, b"\xff\xff\xff\x7fabc")  # echo_in: the device's first subscriber
        wait_for(lambda: len(ros.published["echo_out"]) == 2)
        assert ros.published["echo_out"][1] == String(data="echo: abc")
        ros.subscribers["echo_in"](String(data="pong"))
        wait_for(lambda: len(ros.published["echo_out"]) == 3)
        assert ros.published["echo_out"][2] == String(data="echo: pong")

        response = ros.servers["mower_state"](MowerStateRequest(mask=6, start=True))
        assert response == MowerStateResponse(accepted=True, state=6, message="served by C++")

        wait_for(lambda: ros.published.get("imu"))
        imu = ros.published["imu"][-1]
        assert imu.header.frame_id == "imu_link" and imu.orientation.w == 1.0
        assert imu.angular_velocity.z == -0.125
        assert list(imu.orientation_covariance) == [0.5, 0, 0, 0, 0.25, 0, 0, 0, -1.0]
        assert 1000 <= imu.header.stamp.secs < 1000 + GENEROUS  # host time (1000.5 s) plus time since the sync

        bridge.shutdown()  # TX_STOP: the device stops publishing (it published every 50 ms)
        last_change = [time.monotonic(), len(ros.published["chatter"])]

        def quiet_for_a_second():
            if len(ros.published["chatter"]) != last_change[1]:
                last_change[:] = [time.monotonic(), len(ros.published["chatter"])]
            return time.monotonic() - last_change[0] > 1.0

        wait_for(quiet_for_a_second)
        assert bridge.decoder.stats.bad_frames == 0
    finally:
        running = False
        reader.join()
        pty.close()
        assert proc.wait(timeout=GENEROUS) == 0


def test_sketch_builds_for_the_atmega2560(built):
    _, _, out = built
    avr = "/usr/share/arduino/hardware/arduino/avr"
    subprocess.run(["avr-g++", "-mmcu=atmega2560", "-DF_CPU=16000000L", "-DARDUINO=10805", "-DARDUINO_AVR_MEGA2560",
                    "-std=gnu++11", "-Os", "-Wall", "-Wextra", "-Werror", "-fno-exceptions", "-fno-threadsafe-statics",
                    "-c", "-I", f"{avr}/cores/arduino", "-I", f"{avr}/variants/mega", "-I", ROS_LIB,
                    "-I", str(out / "include"), os.path.join(ROS_LIB, "host", "avr_compile_check.cpp"),
                    "-o", str(out / "avr_compile_check.o")], check=True)


ROUNDTRIP_TYPES = ["sensor_msgs/Imu", "nav_msgs/Odometry", "sensor_msgs/LaserScan", "std_msgs/Float64MultiArray",
                   "diagnostic_msgs/DiagnosticArray", "sensor_msgs/JointState", "rosshaun_msgs/SrfRaw",
                   "rosshaun_msgs/Status", "std_msgs/Int64", "std_msgs/Duration", "sensor_msgs/NavSatFix",
                   "std_msgs/UInt8MultiArray", "std_msgs/Int8MultiArray", "rosserial_msgs/TopicInfo"]
INT_RANGES = {"int8": 7, "uint8": 8, "byte": 7, "char": 8, "int16": 15, "uint16": 16, "int32": 31, "uint32": 32,
              "int64": 63, "uint64": 64}


def random_value(slot_type, rng):
    """A random value of a genpy slot type, down to its primitives."""
    import genpy
    if slot_type.endswith("]"):
        base, size = slot_type[:-1].split("[")
        count = int(size) if size else rng.randrange(0, 4)
        if base in ("uint8", "char"):
            return bytes(rng.randrange(256) for _ in range(count))
        return [random_value(base, rng) for _ in range(count)]
    if slot_type in INT_RANGES:
        bits = INT_RANGES[slot_type]
        return rng.randrange(-2 ** bits, 2 ** bits) if not slot_type.startswith("u") and slot_type != "char" \
            else rng.randrange(0, 2 ** bits)
    if slot_type == "bool":
        return rng.random() < 0.5
    if slot_type == "float32":
        return struct.unpack("<f", struct.pack("<f", rng.uniform(-1e6, 1e6)))[0]
    if slot_type == "float64":
        return rng.uniform(-1e12, 1e12)
    if slot_type == "string":
        return "".join(rng.choice("abcxyz_/ 019") for _ in range(rng.randrange(0, 12)))
    if slot_type == "time":
        return genpy.Time(rng.randrange(2 ** 32), rng.randrange(10 ** 9))
    if slot_type == "duration":
        return genpy.Duration(rng.randrange(-2 ** 31, 2 ** 31), rng.randrange(10 ** 9))
    cls = roslib.message.get_message_class("std_msgs/Header" if slot_type == "Header" else slot_type)
    return random_message(cls, rng)


def random_message(cls, rng):
    msg = cls()
    for name, slot_type in zip(cls.__slots__, cls._slot_types):
        setattr(msg, name, random_value(slot_type, rng))
    return msg


def test_generated_code_reserializes_genpy_bytes_exactly(built):
    """Per type: bytes from genpy -> C++ deserialize -> C++ serialize -> the same bytes. One C++
    object per type takes all its messages, as a subscriber's does, so arrays grow and shrink."""
    _, _, out = built
    generate(str(out / "include"), ROUNDTRIP_TYPES)
    includes = "".join(f'#include "{t}.h"\n' for t in ROUNDTRIP_TYPES)
    cases = "".join(f'  if (strcmp(type, "{t}") == 0) {{ static {t.replace("/", "::")} m; return roundtrip(m, in, out); }}\n'
                    for t in ROUNDTRIP_TYPES)
    source = out / "roundtrip.cpp"
    source.write_text(f"""#include <stdio.h>
#include <string.h>
{includes}
static unsigned char in[65536], out[65536];
static int roundtrip(ros::Msg &m, unsigned char *i, unsigned char *o) {{ m.deserialize(i); return m.serialize(o); }}
static int dispatch(const char *type) {{
{cases}  return -1;
}}
int main() {{
  char type[128];
  unsigned length;
  while (scanf("%127s %u", type, &length) == 2) {{
    for (unsigned k = 0; k < length; k++) {{ unsigned b; if (scanf("%2x", &b) != 1) return 2; in[k] = (unsigned char)b; }}
    ros::input_end() = in + length;  // as the NodeHandle does around its callbacks
    int n = dispatch(type);
    printf("%d ", n);
    for (int k = 0; k < n; k++) printf("%02x", out[k]);
    printf("\\n");
  }}
  return 0;
}}
""")
    binary = out / "roundtrip"
    subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-g", *SANITIZE, "-I", ROS_LIB,
                    "-I", str(out / "include"), str(source), "-o", str(binary)], check=True)
    rng = random.Random(5)
    cases, lines = [], []
    for type_name in ROUNDTRIP_TYPES:
        cls = roslib.message.get_message_class(type_name)
        for _ in range(20):
            data = serialize(random_message(cls, rng))
            cases.append((type_name, data))
            lines.append(f"{type_name} {len(data)} {data.hex() or '00'}")
    # Then garbage: random bytes, and the valid payloads with a corrupted byte. The answers are
    # not checked, only that the sanitized build neither crashes nor touches memory it must not.
    for type_name, data in list(cases):
        damaged = bytearray(data or b"\x00")
        damaged[rng.randrange(len(damaged))] = rng.choice([0xFF, 0x7F, 0x80, rng.randrange(256)])
        for junk in (bytes(damaged), rng.randbytes(rng.randrange(1, 64))):
            lines.append(f"{type_name} {len(junk)} {junk.hex()}")
    result = subprocess.run([str(binary)], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    assert len(result.stdout.split("\n")) == len(lines) + 1
    answers = result.stdout.split("\n")[:len(cases)]
    assert len(answers) == len(cases)
    for (type_name, data), answer in zip(cases, answers):
        length, _, hex_bytes = answer.partition(" ")
        assert int(length) == len(data) and hex_bytes == data.hex(), type_name
