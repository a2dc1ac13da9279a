"""state_mux arbitration, ROS-free: several remote sources ask for controller states; the one with
the highest priority among those heard within their timeout wins (thesis listing A.3).

Config (the ``topics`` parameter, as in the thesis)::

    topics:
      - name: ps3
        states: {reset: true, start: true, mow: true, estop: true}
        timeout: 0.5
        priority: 50
      - name: cutter_controller
        states: {reset: false, start: false, mow: true, estop: false}
        timeout: 1.5
        priority: 10

Each source publishes std_msgs/Bool on ``<name>/<state>`` for each state it may request (ps3/start,
ps3/mow, ...); a source allowed exactly one state may also use the thesis's ``<name>/state``.
A request is forwarded as a ChangeState (mask bit of that state) only when no source of higher
priority was heard within its own timeout; a request for a state the source is not allowed is
refused. The e-stop is never held back by priority: stopping is always allowed to whoever may.
"""
import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

STATE_NAMES = ("reset", "start", "mow", "estop")
MASK_BITS = {"reset": 1, "start": 2, "mow": 4, "estop": 8}


class ConfigError(ValueError):
    """A state_mux config is malformed (the field is named)."""


@dataclass(frozen=True)
class Source:
    name: str
    states: Tuple[str, ...]  # the states this source may request
    timeout: float           # [s]
    priority: int

    def topics(self) -> List[Tuple[str, str]]:
        """(topic relative to the node's namespace, state) pairs to subscribe."""
        pairs = [(f"{self.name}/{state}", state) for state in self.states]
        if len(self.states) == 1:
            pairs.append((f"{self.name}/state", self.states[0]))
        return pairs


def parse_config(topics, where="~topics") -> Tuple[Source, ...]:
    """Sources from the ``topics`` parameter; raises ConfigError naming ``where`` and the field."""
    if not isinstance(topics, list) or not topics:
        raise ConfigError(f"{where}: expected a non-empty list of sources")
    sources = []
    for i, item in enumerate(topics):
        at = f"{where}[{i}]"
        if not isinstance(item, dict):
            raise ConfigError(f"{at}: expected a mapping with name, states, timeout, priority")
        unknown = set(item) - {"name", "states", "timeout", "priority"}
        if unknown:
            raise ConfigError(f"{at}: unknown field(s) {', '.join(sorted(unknown))}")
        for key in ("name", "states", "timeout", "priority"):
            if key not in item:
                raise ConfigError(f"{at}.{key}: missing")
        name = item["name"]
        if not isinstance(name, str) or not name or not all(c.isalnum() or c in "_/" for c in name) \
                or name.startswith("/") or name.endswith("/"):
            raise ConfigError(f"{at}.name: expected a relative topic name, got {name!r}")
        states = item["states"]
        if not isinstance(states, dict):
            raise ConfigError(f"{at}.states: expected a mapping of state to true/false")
        bad = set(states) - set(STATE_NAMES)
        if bad:
            raise ConfigError(f"{at}.states: unknown state(s) {', '.join(sorted(bad))}; "
                              f"known: {', '.join(STATE_NAMES)}")
        for state, allowed in states.items():
            if not isinstance(allowed, bool):
                raise ConfigError(f"{at}.states.{state}: expected true or false, got {allowed!r}")
        allowed_states = tuple(s for s in STATE_NAMES if states.get(s, False))
        if not allowed_states:
            raise ConfigError(f"{at}.states: allows no state")
        timeout = item["timeout"]
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not math.isfinite(timeout) \
                or timeout <= 0:
            raise ConfigError(f"{at}.timeout: expected a number of seconds > 0, got {timeout!r}")
        priority = item["priority"]
        if isinstance(priority, bool) or not isinstance(priority, int) or not 0 <= priority <= 255:
            raise ConfigError(f"{at}.priority: expected an integer 0..255, got {priority!r}")
        sources.append(Source(name, allowed_states, float(timeout), priority))
    names = [s.name for s in sources]
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(f"{where}: name {name!r} appears more than once")
    priorities = [s.priority for s in sources]
    for s in sources:
        if priorities.count(s.priority) > 1:
            raise ConfigError(f"{where}: priority {s.priority} is used by more than one source ({s.name})")
    return tuple(sorted(sources, key=lambda s: -s.priority))


@dataclass(frozen=True)
class Decision:
    forwarded: bool
    mask: int = 0
    values: Tuple[Tuple[str, bool], ...] = ()
    reason: str = ""


class StateMux:
    """Arbitration between the configured sources. ``now`` is a time in seconds (ROS time)."""

    def __init__(self, sources):
        self._sources: Dict[str, Source] = {s.name: s for s in sources}
        self._heard: Dict[str, float] = {}
        self.refused = 0
        self.suppressed = 0

    @property
    def sources(self) -> Tuple[Source, ...]:
        return tuple(sorted(self._sources.values(), key=lambda s: -s.priority))

    def active(self, now: float) -> Optional[Source]:
        """The source in control: the highest priority heard within its timeout, else None."""
        for source in self.sources:
            heard = self._heard.get(source.name)
            if heard is not None and now - heard <= source.timeout:
                return source
        return None

    def offer(self, name: str, state: str, value: bool, now: float) -> Decision:
        source = self._sources.get(name)
        if source is None:
            self.refused += 1
            return Decision(False, reason=f"unknown source {name!r}")
        if state not in source.states:
            self.refused += 1
            return Decision(False, reason=f"{name} may not request {state}")
        self._heard[name] = now
        winner = self.active(now)
        if winner is not None and winner.name != name and not (state == "estop" and value):
            self.suppressed += 1
            return Decision(False, reason=f"{winner.name} (priority {winner.priority}) is in control")
        return Decision(True, MASK_BITS[state], ((state, bool(value)),))

    def reset(self) -> None:
        """hardware/reset: forget who was heard, so the next request of any source takes control."""
        self._heard.clear()
