"""The Mega's Status messages read for the rest of the system, ROS-free: diagnostics level and text,
the robot's reset button as an event, and staleness when the controller goes quiet."""
from dataclasses import dataclass
from typing import List, Optional, Tuple

from .transitions import TransitionTable

OK, WARN, ERROR, STALE = 0, 1, 2, 3  # diagnostic_msgs/DiagnosticStatus levels

# Why a state is not OK, for the diagnostics message.
_STATE_LEVEL = {
    "INIT": (WARN, "waiting for the first time sync"),
    "IDLE": (OK, "idle"),
    "RUN": (OK, "driving"),
    "MOW": (OK, "driving, blade on"),
    "BLOCKED": (WARN, "bumper closed: blade off, only backing off accepted"),
    "ERROR": (ERROR, "e-stop latched: release the e-switch and reset"),
    "SLEEP": (WARN, "link to ROS lost: motors stopped"),
}


@dataclass(frozen=True)
class StatusFields:
    """The fields of rosshaun_msgs/Status that the diagnostics use."""

    state: int
    last_event: int
    bumper_left: bool
    bumper_right: bool
    e_switch: bool
    button_start: bool
    button_reset: bool
    relay_drive: bool
    relay_cutter: bool
    loop_time_us: int
    sync_age_ms: int

    @classmethod
    def of(cls, msg) -> "StatusFields":
        return cls(**{name: getattr(msg, name) for name in cls.__dataclass_fields__})


class ControllerMonitor:
    """Feed every Status; ask for diagnostics, reset-button presses and staleness."""

    def __init__(self, table: TransitionTable, stale_after: float = 2.0):
        self._table = table
        self._stale_after = stale_after
        self._last: Optional[StatusFields] = None
        self._last_time: Optional[float] = None
        self._reset_pressed = False
        self.count = 0

    @property
    def last(self) -> Optional[StatusFields]:
        return self._last

    def state_name(self, code: int) -> str:
        return self._table.states[code] if 0 <= code < len(self._table.states) else f"UNKNOWN({code})"

    def feed(self, status: StatusFields, now: float) -> bool:
        """Returns True when the robot's reset button was just pressed (rising edge)."""
        pressed = status.button_reset and not self._reset_pressed
        self._reset_pressed = status.button_reset
        self._last, self._last_time = status, now
        self.count += 1
        return pressed

    def in_state(self, name: str) -> bool:
        return self._last is not None and self.state_name(self._last.state) == name

    def diagnose(self, now: float) -> Tuple[int, str, List[Tuple[str, str]]]:
        if self._last is None:
            return STALE, "no ardu_status received yet", []
        s = self._last
        age = now - self._last_time
        name = self.state_name(s.state)
        if age > self._stale_after:
            level, message = STALE, f"no ardu_status for {age:.1f} s (last state {name})"
        elif name in _STATE_LEVEL:
            level, message = _STATE_LEVEL[name]
            message = f"{name}: {message}"
        else:
            level, message = ERROR, f"unknown controller state {s.state}"
        values = [("state", name), ("last_event", self._table.event_name(s.last_event))]
        values += [(field, str(getattr(s, field))) for field in
                   ("bumper_left", "bumper_right", "e_switch", "button_start", "button_reset", "relay_drive",
                    "relay_cutter", "loop_time_us", "sync_age_ms")]
        return level, message, values
