"""Mode switching for the launcher node: one operating mode (idle, mapping, mowing) at a time.

The node turns a Launch request into a switch: stop the previous mode's launch (all its nodes)
first, then start the new one. While a switch is in progress further requests are refused, so
mapping and mowing never run together (the Pi cannot carry both). Starting and stopping are
injected, so this logic is tested without roslaunch; ``shut_down_launch`` is the stopping the
node injects.
"""
import threading
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional

IDLE = "idle"
MAPPING = "mapping"
MOWING = "mowing"
MODE_NAMES = (IDLE, MAPPING, MOWING)  # index = rosshaun_msgs/Launch mode constant


class LauncherConfigError(ValueError):
    """The launcher's ~modes parameter is malformed (the field is named)."""


@dataclass(frozen=True)
class ModeLaunch:
    """What to launch for a mode: a launch file and its arguments (``name:=value`` strings)."""

    file: str
    args: tuple = ()


def parse_modes(data, resolve_file: Callable[[str], str]) -> Dict[str, Optional[ModeLaunch]]:
    """``~modes``: {mapping: {file: ..., args: {k: v}}, mowing: {...}}; idle launches nothing.
    ``resolve_file`` turns ``package/file.launch`` or a path into an existing absolute path."""
    if not isinstance(data, dict):
        raise LauncherConfigError("~modes: expected a mapping of mode name to {file, args}")
    unknown = set(data) - {MAPPING, MOWING}
    if unknown:
        raise LauncherConfigError(f"~modes: unknown mode(s) {', '.join(sorted(unknown))}; known: {MAPPING}, {MOWING}")
    modes: Dict[str, Optional[ModeLaunch]] = {IDLE: None}
    for name in (MAPPING, MOWING):
        spec = data.get(name)
        if spec is None:
            raise LauncherConfigError(f"~modes/{name}: missing")
        if not isinstance(spec, dict) or not isinstance(spec.get("file"), str):
            raise LauncherConfigError(f"~modes/{name}/file: must be a launch file")
        args = spec.get("args", {}) or {}
        if not isinstance(args, dict):
            raise LauncherConfigError(f"~modes/{name}/args: must be a mapping of argument to value")
        try:
            path = resolve_file(spec["file"])
        except (OSError, ValueError) as e:
            raise LauncherConfigError(f"~modes/{name}/file: {e}") from e
        modes[name] = ModeLaunch(path, tuple(f"{k}:={_arg(v)}" for k, v in sorted(args.items())))
    return modes


def _arg(value) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)


@dataclass
class SwitchResult:
    accepted: bool
    mode: str
    message: str = ""


class ModeSwitcher:
    """The launcher's state: the active mode and its running launch, one switch at a time.

    ``start(ModeLaunch) -> handle`` and ``stop(handle)`` do the launching; ``on_change(mode)``
    is told the active mode after every switch (the node publishes it latched).
    """

    def __init__(self, modes, start, stop, on_change=lambda mode: None):
        self.modes = modes
        self._start, self._stop, self._on_change = start, stop, on_change
        self.active = IDLE
        self._handle = None
        self._switching = threading.Lock()
        self.history: List[str] = [IDLE]

    def request(self, mode: str) -> SwitchResult:
        if mode not in self.modes:
            return SwitchResult(False, self.active, f"unknown mode {mode!r}")
        if not self._switching.acquire(blocking=False):
            return SwitchResult(False, self.active, f"a switch is in progress; {mode} refused")
        try:
            if mode == self.active:
                return SwitchResult(True, mode, f"already in {mode}")
            if self._handle is not None:
                self._stop(self._handle)  # the old mode's nodes go first
                self._handle = None
                self.active = IDLE
            launch = self.modes[mode]
            if launch is not None:
                self._handle = self._start(launch)
            self.active = mode
            self.history.append(mode)
            self._on_change(mode)
            return SwitchResult(True, mode)
        except Exception as e:  # a failed start leaves the robot idle, never half in a mode
            self.active = IDLE
            self._handle = None
            self._on_change(IDLE)
            return SwitchResult(False, IDLE, f"switch to {mode} failed: {e}")
        finally:
            self._switching.release()

    def shutdown(self):
        with self._switching:
            if self._handle is not None:
                self._stop(self._handle)
                self._handle = None
            self.active = IDLE


def shut_down_launch(parent):
    """Shut a roslaunch ``ROSLaunchParent`` down, its XML-RPC server's thread included.

    roslaunch's XmlRpcNode.shutdown only closes the server's socket: its serve_forever loop keeps
    polling the closed socket at a full core for the rest of the process (ros/ros_comm#2238,
    never fixed in ROS 1). In the launcher that was the mapping mode's server, from the switch to
    mowing on: 0.4 core plus as much again in the contention for the interpreter lock, the
    biggest consumer of the whole mowing stack on the 2-core demo machine (session 9). Asking
    the loop to stop after the shutdown ends it; the request runs in a thread of its own because
    socketserver's shutdown waits for a loop that might never have started."""
    server = getattr(getattr(parent, "server", None), "server", None)
    parent.shutdown()
    if server is not None:
        threading.Thread(target=server.shutdown, name="launch_server_stop", daemon=True).start()
