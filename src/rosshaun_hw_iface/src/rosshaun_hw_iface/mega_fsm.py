"""The Mega controller's state machine in Python: the twin of firmware/mega/controller.cpp that the
emulated Mega in rosshaun_sim runs. The transitions come from the same table file
(``config/mega_transitions.yaml``); what the table cannot say (level events from the inputs, the
link watchdog, outputs per state, the BLOCKED back-off rule) follows controller.cpp line by line.

    >>> mega = MegaController()
    >>> mega.note_sync(0); mega.update(0, bumper=False, e_switch=False); mega.state
    'IDLE'
"""
from typing import Optional, Tuple

from .transitions import TransitionTable, load_table

E_SWITCH_RELEASED = "E_SWITCH_RELEASED"
MASK_RESET, MASK_START, MASK_MOW, MASK_ESTOP = 1, 2, 4, 8


def _reverses(wheel: float, last: float) -> bool:
    return wheel == 0.0 or wheel * last < 0.0


class MegaController:
    """Times are integer milliseconds (the firmware's millis(), wrapping at 2^32)."""

    def __init__(self, link_timeout_ms: int = 450, table: Optional[TransitionTable] = None):
        self.table = table or load_table()
        self.state = "INIT"
        self.last_event = 0
        self.link_timeout_ms = link_timeout_ms
        self._last_sync_ms: Optional[int] = None
        self.command = (0.0, 0.0)
        self._last_step = (0.0, 0.0)
        self.refused_setpoints = 0

    @property
    def state_code(self) -> int:
        return self.table.state_code(self.state)

    def handle(self, event: str, e_switch_pressed: bool) -> bool:
        guards = set() if e_switch_pressed else {E_SWITCH_RELEASED}
        if not self.table.fires(self.state, event, guards):
            return False
        self.last_event = self.table.event(event).code
        self._enter(self.table.next_state(self.state, event, guards))
        return True

    def _enter(self, state: str) -> None:
        if state != self.state:
            self.state = state
            self.command = (0.0, 0.0)

    def note_sync(self, now_ms: int) -> None:
        self._last_sync_ms = now_ms & 0xFFFFFFFF

    def sync_age(self, now_ms: int) -> int:
        if self._last_sync_ms is None:
            return 0xFFFFFFFF
        return (now_ms - self._last_sync_ms) & 0xFFFFFFFF

    def link_up(self, now_ms: int) -> bool:
        return self._last_sync_ms is not None and self.sync_age(now_ms) < self.link_timeout_ms

    def update(self, now_ms: int, bumper: bool, e_switch: bool) -> None:
        if e_switch:
            self.handle("ESTOP", True)
        self.handle("LINK_UP" if self.link_up(now_ms) else "LINK_LOST", e_switch)
        self.handle("BUMPER_CLOSED" if bumper else "BUMPER_OPEN", e_switch)

    def request(self, mask: int, reset: bool, start: bool, mow: bool, estop: bool,
                e_switch_pressed: bool) -> Tuple[bool, str]:
        steps = (
            (MASK_ESTOP, "ESTOP" if estop else None, "estop refused"),
            (MASK_RESET, "RESET" if reset else None,
             "reset refused: e-switch still pressed" if e_switch_pressed else "reset refused in this state"),
            (MASK_START, "START" if start else "STOP", "start refused in this state" if start else "stop refused"),
            (MASK_MOW, "MOW_ON" if mow else "MOW_OFF", "mow refused: not running" if mow else "mow off refused"),
        )
        accepted, why = True, ""
        for bit, event, refusal in steps:
            if not mask & bit or event is None:
                continue
            if self.handle(event, e_switch_pressed):
                continue
            if self.state in self.table.event(event).satisfied_in:
                continue
            if accepted:
                why = refusal
            accepted = False
        return accepted, why

    def setpoint(self, left: float, right: float) -> bool:
        if self.state in ("RUN", "MOW"):
            self.command = (left, right)
            if left != 0.0 or right != 0.0:
                self._last_step = (left, right)
            return True
        if self.state == "BLOCKED" and _reverses(left, self._last_step[0]) and _reverses(right, self._last_step[1]):
            self.command = (left, right)
            return True
        self.command = (0.0, 0.0)
        if left != 0.0 or right != 0.0:
            self.refused_setpoints += 1
        return left == 0.0 and right == 0.0

    @property
    def drive_relay(self) -> bool:
        return self.state in ("RUN", "MOW", "BLOCKED")

    @property
    def cutter_relay(self) -> bool:
        return self.state == "MOW"
