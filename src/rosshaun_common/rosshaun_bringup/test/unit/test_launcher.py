"""The launcher's mode switching: previous mode stopped first, one switch at a time, failures idle."""
import socketserver
import threading

import pytest

from rosshaun_bringup.launcher import (IDLE, MAPPING, MOWING, LauncherConfigError, ModeLaunch, ModeSwitcher,
                                      parse_modes, shut_down_launch)

MODES = {IDLE: None, MAPPING: ModeLaunch("/m/mapping.launch"), MOWING: ModeLaunch("/m/mowing.launch", ("sim:=true",))}


class FakeLaunch:
    def __init__(self):
        self.log = []
        self.running = set()

    def start(self, launch):
        self.log.append(("start", launch.file))
        self.running.add(launch.file)
        return launch.file

    def stop(self, handle):
        self.log.append(("stop", handle))
        self.running.remove(handle)


def test_switch_stops_previous_first():
    fake, changes = FakeLaunch(), []
    s = ModeSwitcher(MODES, fake.start, fake.stop, changes.append)
    assert s.request(MAPPING).accepted
    assert s.request(MOWING).accepted
    assert s.request(MAPPING).accepted
    assert fake.log == [("start", "/m/mapping.launch"), ("stop", "/m/mapping.launch"), ("start", "/m/mowing.launch"),
                        ("stop", "/m/mowing.launch"), ("start", "/m/mapping.launch")]
    assert fake.running == {"/m/mapping.launch"}
    assert changes == [MAPPING, MOWING, MAPPING]


def test_idle_stops_everything_and_same_mode_is_noop():
    fake = FakeLaunch()
    s = ModeSwitcher(MODES, fake.start, fake.stop)
    s.request(MOWING)
    assert s.request(MOWING).message == "already in mowing"
    assert s.request(IDLE).accepted and fake.running == set()
    assert s.active == IDLE


def test_second_request_during_a_switch_is_refused():
    started, release = threading.Event(), threading.Event()
    fake = FakeLaunch()

    def slow_start(launch):
        started.set()
        release.wait(5)
        return fake.start(launch)

    s = ModeSwitcher(MODES, slow_start, fake.stop)
    worker = threading.Thread(target=s.request, args=(MAPPING,))
    worker.start()
    assert started.wait(5)
    refused = s.request(MOWING)
    release.set()
    worker.join(5)
    assert not refused.accepted and "in progress" in refused.message
    assert s.active == MAPPING


def test_failed_start_leaves_the_robot_idle():
    fake, changes = FakeLaunch(), []

    def broken(_launch):
        raise RuntimeError("no such node")

    s = ModeSwitcher(MODES, broken, fake.stop, changes.append)
    result = s.request(MAPPING)
    assert not result.accepted and "no such node" in result.message
    assert s.active == IDLE and changes == [IDLE]


def test_parse_modes_resolves_files_and_args(tmp_path):
    launch = tmp_path / "m.launch"
    launch.write_text("<launch/>")

    def resolve(spec):
        if spec != "pkg/m.launch":
            raise ValueError(f"launch file {spec} not found")
        return str(launch)

    modes = parse_modes({"mapping": {"file": "pkg/m.launch", "args": {"sim": True, "world": "small_lawn"}},
                         "mowing": {"file": "pkg/m.launch"}}, resolve)
    assert modes[MAPPING] == ModeLaunch(str(launch), ("sim:=true", "world:=small_lawn"))
    assert modes[IDLE] is None
    with pytest.raises(LauncherConfigError, match="~modes/mowing: missing"):
        parse_modes({"mapping": {"file": "pkg/m.launch"}}, resolve)
    with pytest.raises(LauncherConfigError, match="~modes/mapping/file: launch file x not found"):
        parse_modes({"mapping": {"file": "x"}, "mowing": {"file": "pkg/m.launch"}}, resolve)
    with pytest.raises(LauncherConfigError, match="unknown mode"):
        parse_modes({"dancing": {}}, resolve)


class _XmlRpcNodeLike:
    """The part of roslaunch's XmlRpcNode that matters here: a thread that re-enters
    serve_forever until shut down, and a shutdown that only closes the socket."""

    def __init__(self):
        self.server = socketserver.TCPServer(("127.0.0.1", 0), socketserver.BaseRequestHandler)
        self.is_shutdown = False
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.is_shutdown:
            try:
                self.server.serve_forever(poll_interval=0.05)
            except (OSError, ValueError):
                pass

    def shutdown(self):
        self.is_shutdown = True
        server, self.server = self.server, None
        server.socket.close()
        server.server_close()


class _LaunchParentLike:
    def __init__(self):
        self.server = _XmlRpcNodeLike()
        self.shut_down = False

    def shutdown(self):
        self.shut_down = True
        self.server.shutdown()


def test_shutting_a_launch_down_ends_its_server_thread():
    parent = _LaunchParentLike()
    thread = parent.server.thread
    shut_down_launch(parent)
    thread.join(timeout=30.0)
    assert parent.shut_down
    assert not thread.is_alive()


def test_a_plain_shutdown_leaves_the_server_thread_running():
    # what shut_down_launch works around (ros/ros_comm#2238): the loop outlives the socket
    parent = _LaunchParentLike()
    thread = parent.server.thread
    server = parent.server.server
    parent.shutdown()
    thread.join(timeout=0.5)
    assert thread.is_alive()
    server.shutdown()
    thread.join(timeout=30.0)
    assert not thread.is_alive()


def test_shutting_down_a_launch_without_a_server():
    class Bare:
        server = None
        shut_down = False

        def shutdown(self):
            self.shut_down = True

    bare = Bare()
    shut_down_launch(bare)
    assert bare.shut_down
