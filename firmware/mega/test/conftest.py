"""Fixtures of the Mega firmware tests: the host build of the state machine and step math.

The host tests compile controller.cpp and stepper_math.cpp — the same files the sketch uses — with
g++ against a transition_table.h generated from the shared YAML table, and talk to the result
(test/host_driver.cpp) line by line.
"""
import os
import subprocess

import pytest

from rosshaun_hw_iface.transitions import default_path, load_table

SKETCH_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GENERATOR = os.path.join(SKETCH_DIR, "tools", "gen_transitions.py")
PYTHON = "/usr/bin/python3"


class HostController:
    """One host_driver process: each method sends a command and returns the parsed answer."""

    def __init__(self, executable):
        self._proc = subprocess.Popen([executable], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def close(self):
        self._proc.stdin.close()
        self._proc.wait(timeout=30)

    def raw(self, line):
        self._proc.stdin.write(line + "\n")
        self._proc.stdin.flush()
        answer = self._proc.stdout.readline().strip()
        if not answer or answer.startswith("error"):
            raise RuntimeError(f"host_driver: {line!r} -> {answer!r}")
        return answer

    @staticmethod
    def parse(answer):
        """'fired 1 state RUN event 3 left 0 ...' -> {'fired': '1', 'state': 'RUN', ...}."""
        words = answer.split()
        if "why" in words:
            i = words.index("why")
            why = " ".join(words[i + 1:])
            words = words[:i]
        else:
            why = None
        result = dict(zip(words[0::2], words[1::2]))
        if why is not None:
            result["why"] = why
        return result

    def cmd(self, line):
        return self.parse(self.raw(line))

    def reset(self, timeout_ms=450):
        return self.cmd(f"new {timeout_ms}")

    def event(self, name, e_switch=False):
        return self.cmd(f"event {name} {int(e_switch)}")

    def sync(self, now_ms):
        return self.cmd(f"sync {now_ms}")

    def update(self, now_ms, bumper_left=False, bumper_right=False, e_switch=False):
        return self.cmd(f"update {now_ms} {int(bumper_left)} {int(bumper_right)} {int(e_switch)}")

    def request(self, mask, reset=False, start=False, mow=False, estop=False, e_switch=False):
        return self.cmd(f"request {mask} {int(reset)} {int(start)} {int(mow)} {int(estop)} {int(e_switch)}")

    def setpoint(self, left, right):
        return self.cmd(f"setpoint {left!r} {right!r}")

    def period(self, omega, steps_per_rev):
        return float(self.raw(f"period {omega!r} {steps_per_rev!r}"))

    def timer(self, period_us, f_cpu):
        words = self.raw(f"timer {period_us!r} {f_cpu}").split()
        if words[0] == "none":
            return None
        return {"prescaler": int(words[1]), "top": int(words[2]), "cs_bits": int(words[3]),
                "period_us": float(words[4])}


@pytest.fixture(scope="session")
def table():
    return load_table()


@pytest.fixture(scope="session")
def host_driver_executable(tmp_path_factory):
    build = tmp_path_factory.mktemp("mega_host")
    header = build / "transition_table.h"
    subprocess.run([PYTHON, GENERATOR, default_path(), str(header)], check=True)
    exe = build / "host_driver"
    sources = [os.path.join(SKETCH_DIR, name) for name in ("controller.cpp", "stepper_math.cpp")]
    sources.append(os.path.join(SKETCH_DIR, "test", "host_driver.cpp"))
    subprocess.run(["g++", "-std=c++11", "-Wall", "-Wextra", "-Werror", "-O1", f"-I{build}", f"-I{SKETCH_DIR}",
                    *sources, "-o", str(exe)], check=True)
    return str(exe)


@pytest.fixture
def mega(host_driver_executable):
    controller = HostController(host_driver_executable)
    yield controller
    controller.close()
