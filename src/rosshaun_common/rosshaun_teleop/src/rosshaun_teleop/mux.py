"""Velocity multiplexer with yocs_cmd_vel_mux's configuration and arbitration.

Config (YAML, yocs_cmd_vel_mux's format; the thesis's listing 4.6 ships as
``config/cmd_vel_mux.yaml``)::

    subscribers:
      - name:       "Onboard joystick"   # shown on the `active` topic
        topic:      "joy_vel"
        timeout:    0.5                  # [s] input counts as gone after this silence
        priority:   10                   # higher wins
        short_desc: "PS3 pad"            # optional
    publisher: "cmd_vel"

Arbitration (``VelocityMux``): a message is forwarded if no input is active, if it comes from the
active input, or if its input has a strictly higher priority than the active one; it then makes
its input the active one. The active input is released when it has been silent for its timeout,
and the mux reports ``idle``. Nothing is published on release: the last sender's final message
(a zero, from a well-behaved teleop) stands.
"""
from dataclasses import dataclass
from typing import List, Optional

import yaml

IDLE = "idle"


class MuxConfigError(ValueError):
    """The mux configuration is malformed; the message names the source and the field."""


@dataclass(frozen=True)
class MuxInput:
    name: str
    topic: str
    timeout: float
    priority: int
    short_desc: str = ""


@dataclass(frozen=True)
class MuxConfig:
    inputs: List[MuxInput]
    publisher: str


def parse_mux_config(data, source="<config>") -> MuxConfig:
    if not isinstance(data, dict):
        raise MuxConfigError(f"{source}: expected a mapping with 'subscribers' and 'publisher'")
    subs = data.get("subscribers")
    if not isinstance(subs, list) or not subs:
        raise MuxConfigError(f"{source}: 'subscribers' must be a non-empty list")
    publisher = data.get("publisher")
    if not isinstance(publisher, str) or not publisher:
        raise MuxConfigError(f"{source}: 'publisher' must be a topic name")
    inputs, names, topics = [], set(), set()
    for i, sub in enumerate(subs):
        where = f"{source}: subscribers[{i}]"
        if not isinstance(sub, dict):
            raise MuxConfigError(f"{where}: expected a mapping")
        unknown = set(sub) - {"name", "topic", "timeout", "priority", "short_desc"}
        if unknown:
            raise MuxConfigError(f"{where}: unknown field(s) {', '.join(sorted(unknown))}")
        for key in ("name", "topic", "timeout", "priority"):
            if key not in sub:
                raise MuxConfigError(f"{where}.{key}: missing")
        name, topic, timeout, priority = sub["name"], sub["topic"], sub["timeout"], sub["priority"]
        if not isinstance(name, str) or not name or name == IDLE:
            raise MuxConfigError(f"{where}.name: must be a non-empty string other than '{IDLE}'")
        if not isinstance(topic, str) or not topic:
            raise MuxConfigError(f"{where}.topic: must be a topic name")
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or timeout <= 0:
            raise MuxConfigError(f"{where}.timeout: must be a number of seconds > 0, got {timeout!r}")
        if isinstance(priority, bool) or not isinstance(priority, int) or priority < 0:
            raise MuxConfigError(f"{where}.priority: must be a whole number >= 0, got {priority!r}")
        if name in names:
            raise MuxConfigError(f"{where}.name: duplicate name {name!r}")
        if topic in topics:
            raise MuxConfigError(f"{where}.topic: {topic!r} is used by two subscribers")
        names.add(name)
        topics.add(topic)
        inputs.append(MuxInput(name, topic, float(timeout), priority, str(sub.get("short_desc", ""))))
    return MuxConfig(inputs, publisher)


def load_mux_config(path) -> MuxConfig:
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise MuxConfigError(f"{path}: cannot read: {e.strerror}") from e
    except yaml.YAMLError as e:
        raise MuxConfigError(f"{path}: not valid YAML: {e}") from e
    return parse_mux_config(data, path)


class VelocityMux:
    """The arbitration, as a pure state machine over (input name, time) events."""

    def __init__(self, inputs: List[MuxInput]):
        self.inputs = {i.name: i for i in inputs}
        self._active: Optional[str] = None
        self._last_seen = {}

    def _expire(self, now: float) -> None:
        if self._active is not None:
            spec = self.inputs[self._active]
            if now - self._last_seen[self._active] > spec.timeout:
                self._active = None

    def offer(self, name: str, now: float) -> bool:
        """A message arrived on input ``name`` at time ``now``; True if it is to be forwarded."""
        self._last_seen[name] = now
        self._expire(now)
        if self._active is None or name == self._active or \
                self.inputs[name].priority > self.inputs[self._active].priority:
            self._active = name
            return True
        return False

    def active(self, now: float) -> str:
        """Name of the input in control at ``now``, or ``idle``."""
        self._expire(now)
        return self._active if self._active is not None else IDLE
