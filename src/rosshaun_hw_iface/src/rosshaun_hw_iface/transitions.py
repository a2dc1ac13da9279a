"""The Mega controller's transition table, loaded and validated from ``config/mega_transitions.yaml``.

One table of ``(state, event [, guard]) -> next state`` is shared by the firmware (its build
generates a C++ header from it), the firmware's host tests, the emulated Mega and its tests::

    >>> table = load_table()
    >>> table.next_state("IDLE", "START", set())
    'RUN'
    >>> table.next_state("ERROR", "RESET", set())  # e-switch still pressed: stays latched
    'ERROR'
"""
import os
from dataclasses import dataclass
from typing import Dict, FrozenSet, Iterable, Optional, Tuple

import yaml

_SOURCE_TREE_PATH = os.path.join(os.path.dirname(__file__), "..", "..", "config", "mega_transitions.yaml")

# ControllerState's constants in order; the table must list exactly these.
CONTROLLER_STATES = ("INIT", "IDLE", "RUN", "MOW", "BLOCKED", "ERROR", "SLEEP")
NO_GUARD = "-"


class TableError(ValueError):
    """The transition table file is malformed (file and field named)."""


@dataclass(frozen=True)
class Event:
    name: str
    code: int
    kind: str  # "level" (raised every loop while its condition holds) or "command"
    satisfied_in: FrozenSet[str]


@dataclass(frozen=True)
class Transition:
    state: str
    event: str
    guard: Optional[str]
    next_state: str


@dataclass(frozen=True)
class TransitionTable:
    states: Tuple[str, ...]
    events: Tuple[Event, ...]
    guards: Tuple[str, ...]
    transitions: Tuple[Transition, ...]

    def state_code(self, name: str) -> int:
        return self.states.index(name)

    def event(self, name: str) -> Event:
        for event in self.events:
            if event.name == name:
                return event
        raise KeyError(name)

    def event_name(self, code: int) -> str:
        """Name of a Status.last_event code; "NONE" for 0 and "UNKNOWN(<code>)" for others."""
        if code == 0:
            return "NONE"
        for event in self.events:
            if event.code == code:
                return event.name
        return f"UNKNOWN({code})"

    def next_state(self, state: str, event: str, guards_holding: Iterable[str]) -> str:
        """The state after ``event`` in ``state`` while the named guards hold (unchanged if no row fires)."""
        holding = set(guards_holding)
        for row in self.transitions:
            if row.state == state and row.event == event and (row.guard is None or row.guard in holding):
                return row.next_state
        return state

    def fires(self, state: str, event: str, guards_holding: Iterable[str]) -> bool:
        holding = set(guards_holding)
        return any(row.state == state and row.event == event and (row.guard is None or row.guard in holding)
                   for row in self.transitions)


def _names(value, where):
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise TableError(f"{where}: expected a list of names")
    if len(set(value)) != len(value):
        raise TableError(f"{where}: names repeated")
    return tuple(value)


def parse_table(data, source="<dict>") -> TransitionTable:
    """Build a TransitionTable from parsed YAML; errors name ``source`` and the field."""
    if not isinstance(data, dict):
        raise TableError(f"{source}: expected a mapping at the top level")
    for key in ("states", "events", "guards", "transitions"):
        if key not in data:
            raise TableError(f"{source}: {key}: missing")
    states = _names(data["states"], f"{source}: states")
    if states != CONTROLLER_STATES:
        raise TableError(f"{source}: states: must be ControllerState's {', '.join(CONTROLLER_STATES)} in order")

    if not isinstance(data["events"], list) or not data["events"]:
        raise TableError(f"{source}: events: expected a non-empty list")
    events = []
    for i, item in enumerate(data["events"]):
        where = f"{source}: events[{i}]"
        if not isinstance(item, dict) or set(item) != {"name", "code", "kind", "satisfied_in"}:
            raise TableError(f"{where}: expected name, code, kind, satisfied_in")
        if not isinstance(item["name"], str) or not item["name"].isidentifier():
            raise TableError(f"{where}.name: expected an identifier, got {item['name']!r}")
        code = item["code"]
        if isinstance(code, bool) or not isinstance(code, int) or not 1 <= code <= 255:
            raise TableError(f"{where}.code: expected an integer 1..255, got {code!r}")
        if item["kind"] not in ("level", "command"):
            raise TableError(f"{where}.kind: expected level or command, got {item['kind']!r}")
        satisfied = _names(item["satisfied_in"], f"{where}.satisfied_in")
        unknown = set(satisfied) - set(states)
        if unknown:
            raise TableError(f"{where}.satisfied_in: unknown state(s) {', '.join(sorted(unknown))}")
        events.append(Event(item["name"], code, item["kind"], frozenset(satisfied)))
    if len({e.name for e in events}) != len(events):
        raise TableError(f"{source}: events: names repeated")
    if len({e.code for e in events}) != len(events):
        raise TableError(f"{source}: events: codes repeated")

    guards = []
    for i, item in enumerate(data["guards"] or []):
        if not isinstance(item, dict) or not isinstance(item.get("name"), str):
            raise TableError(f"{source}: guards[{i}].name: missing")
        guards.append(item["name"])

    event_names = {e.name for e in events}
    rows = []
    seen: Dict[Tuple[str, str, Optional[str]], int] = {}
    if not isinstance(data["transitions"], list):
        raise TableError(f"{source}: transitions: expected a list of [state, event, guard, next]")
    for i, row in enumerate(data["transitions"]):
        where = f"{source}: transitions[{i}]"
        if not isinstance(row, list) or len(row) != 4:
            raise TableError(f"{where}: expected [state, event, guard or -, next state], got {row!r}")
        state, event, guard, nxt = row
        if state not in states:
            raise TableError(f"{where}: unknown state {state!r}")
        if event not in event_names:
            raise TableError(f"{where}: unknown event {event!r}")
        if guard != NO_GUARD and guard not in guards:
            raise TableError(f"{where}: unknown guard {guard!r}")
        if nxt not in states:
            raise TableError(f"{where}: unknown next state {nxt!r}")
        key = (state, event, None if guard == NO_GUARD else guard)
        if key in seen:
            raise TableError(f"{where}: repeats transitions[{seen[key]}] for {state} {event}")
        seen[key] = i
        rows.append(Transition(state, event, key[2], nxt))
    return TransitionTable(states, tuple(events), tuple(guards), tuple(rows))


def default_path() -> str:
    """This package's ``config/mega_transitions.yaml``, from the source tree or via rospkg."""
    if os.path.exists(_SOURCE_TREE_PATH):
        return os.path.normpath(_SOURCE_TREE_PATH)
    import rospkg  # only needed in an install space

    return os.path.join(rospkg.RosPack().get_path("rosshaun_hw_iface"), "config", "mega_transitions.yaml")


def load_table(path: str = None) -> TransitionTable:
    path = os.path.normpath(path or default_path())
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise TableError(f"{path}: cannot read: {e.strerror}") from e
    except yaml.YAMLError as e:
        raise TableError(f"{path}: not valid YAML: {e}") from e
    return parse_table(data, path)
