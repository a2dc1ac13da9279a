"""The firmware's C++ ros_lib, generated and built with g++ on the host, against the Python side
over a pty: the same frame vectors both ways, then a full device through the Python bridge."""
import json
import os
import re
import select
import subprocess
import threading
import time
import tty

import pytest
import roslib.message
import rospkg
from rosshaun_msgs.srv import MowerStateRequest, MowerStateResponse
from std_msgs.msg import String

from rosshaun_hw_iface.rosserial import protocol
from rosshaun_hw_iface.rosserial.bridge import Bridge
from rosshaun_hw_iface.rosserial.client import FdLink
from rosshaun_hw_iface.rosserial.generator import FIRMWARE_TYPES, generate
from rosshaun_hw_iface.rosserial.loopback import RecordingRos
from rosshaun_hw_iface.rosserial.typespec import TypeLoader

HERE = os.path.dirname(os.path.abspath(__file__))
ROS_LIB = os.path.normpath(os.path.join(rospkg.RosPack().get_path("rosshaun_hw_iface"), "..", "..", "firmware", "ros_lib"))
VECTORS = json.load(open(os.path.join(HERE, "..", "data", "rosserial_vectors.json")))["vectors"]
GENEROUS = 60.0  # [s]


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
    subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-I", ROS_LIB, "-I", str(out / "include"),
                    os.path.join(ROS_LIB, "host", "host_device.cpp"), "-o", str(binary)], check=True)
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


class Pty:
    def __init__(self):
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)

    def read_until(self, predicate, timeout=GENEROUS):
        data = b""
        deadline = time.monotonic() + timeout
        while not predicate(data):
            assert time.monotonic() < deadline, f"only got {data.hex()}"
            ready, _, _ = select.select([self.master], [], [], 0.1)
            if ready:
                data += os.read(self.master, 4096)
        return data

    def close(self):
        os.close(self.master)
        os.close(self.slave)


def test_cpp_codec_echoes_the_vectors_byte_exact(built):
    _, binary, _ = built
    pty = Pty()
    proc = subprocess.Popen([binary, "codec-echo", pty.path])
    try:
        expected = b"".join(bytes.fromhex(v["frame"]) for v in VECTORS)
        noise = b"\x00\x13\xfe"  # no sync flag: the C++ decoder skips it
        FdLink(pty.master).write(noise.join(bytes.fromhex(v["frame"]) for v in VECTORS))
        echoed = pty.read_until(lambda d: len(d) >= len(expected))
        assert echoed == expected
        decoded = protocol.FrameDecoder().feed(echoed)
        assert decoded == [protocol.Frame(v["topic_id"], bytes.fromhex(v["payload"])) for v in VECTORS]
    finally:
        pty.close()
        assert proc.wait(timeout=GENEROUS) == 0


def test_cpp_decoder_drops_bad_frames_and_keeps_good_ones(built):
    _, binary, _ = built
    pty = Pty()
    proc = subprocess.Popen([binary, "codec-echo", pty.path])
    try:
        good = protocol.encode_frame(125, b"kept")
        flipped = bytearray(protocol.encode_frame(125, b"lost"))
        flipped[9] ^= 0x10
        FdLink(pty.master).write(bytes(flipped) + good)
        echoed = pty.read_until(lambda d: len(d) >= len(good))
        assert echoed == good
    finally:
        pty.close()
        proc.wait(timeout=GENEROUS)


def test_cpp_device_through_the_python_bridge(built):
    _, binary, _ = built
    pty = Pty()
    ros = RecordingRos()
    ros.params["device_gain"] = 2.5
    ros.proxies["host_mower_state"] = lambda req: MowerStateResponse(accepted=req.estop, state=req.mask, message="host")
    link = FdLink(pty.master)
    bridge = Bridge(ros, link.write, time.monotonic)
    running = True

    def pump():
        while running:
            try:
                data = link.read(0.02)
            except OSError:
                return
            if data:
                bridge.receive(data)
            bridge.tick()

    proc = subprocess.Popen([binary, "device", pty.path])
    reader = threading.Thread(target=pump, daemon=True)
    reader.start()
    try:
        bridge.connected()
        wait_for(lambda: ros.published.get("chatter"))
        assert ros.published["chatter"][0].data.startswith("hello ")
        assert bridge.refused == {} and bridge.synced
        wait_for(lambda: (1, "gain 2.50") in ros.logs)
        wait_for(lambda: (1, "host answered 1 8 host") in ros.logs)  # the device's service client

        wait_for(lambda: "echo_in" in ros.subscribers)
        ros.subscribers["echo_in"](String(data="ping"))
        wait_for(lambda: ros.published.get("echo_out"))
        assert ros.published["echo_out"] == [String(data="echo: ping")]

        response = ros.servers["mower_state"](MowerStateRequest(mask=6, start=True))
        assert response == MowerStateResponse(accepted=True, state=6, message="served by C++")

        wait_for(lambda: ros.published.get("imu"))
        imu = ros.published["imu"][-1]
        assert imu.header.frame_id == "imu_link" and imu.orientation.w == 1.0
        assert imu.angular_velocity.z == -0.125
        assert list(imu.orientation_covariance) == [0.5, 0, 0, 0, 0.25, 0, 0, 0, -1.0]
        assert imu.header.stamp.secs > 0  # time came from the host's sync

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
