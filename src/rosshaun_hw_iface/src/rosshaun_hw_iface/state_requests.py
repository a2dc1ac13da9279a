"""Which ``change_state`` requests the interface node passes on to the Mega, ROS-free.

state_mux forwards every request its winning source sends, and cutter_control sends its blade
decision at 20 Hz whether or not it changed: as one ``mower_state`` service call each, that is a
rosserial round trip to the Mega (and a master lookup) 20 times a second for a relay that already
is where it should be. ``RepeatFilter`` drops a request that repeats the last one the Mega
accepted while the Mega still reports the state that call left it in, and passes one anyway
every ``refresh`` seconds; a request that differs, any reset or e-stop, a changed controller
state (a bumper contact, the e-switch, a button) or a refused or failed call lets the next one
through::

    >>> f = RepeatFilter(refresh=1.0)
    >>> mow = (4, False, False, True, False)        # mask MOW, mow = true
    >>> f.should_call(mow, controller_state=2, now=0.0)
    True
    >>> f.called(mow, accepted=True, state_after=3, now=0.0)
    >>> f.should_call(mow, controller_state=3, now=0.05)  # the Mega is in MOW: nothing to do
    False
    >>> f.should_call(mow, controller_state=2, now=0.1)   # the Mega left MOW on its own
    True
"""
from typing import Optional, Tuple

# mask bits of rosshaun_msgs/ChangeState
RESET, START, MOW, ESTOP = 1, 2, 4, 8

# (mask, reset, start, mow, estop), as in ChangeState and MowerState's request
RequestKey = Tuple[int, bool, bool, bool, bool]

DEFAULT_REFRESH = 1.0  # s: ~state_request_refresh of rosshaun_hw_iface_node


def request_key(mask, reset, start, mow, estop) -> RequestKey:
    """The request's identity: the mask and only the fields it sets."""
    mask = int(mask)
    return (mask, bool(reset) and bool(mask & RESET), bool(start) and bool(mask & START),
            bool(mow) and bool(mask & MOW), bool(estop) and bool(mask & ESTOP))


class RepeatFilter:
    """Drops repeats of the last accepted request (see the module docstring). ``refresh`` 0
    passes every request, as the interface node did before."""

    def __init__(self, refresh: float = DEFAULT_REFRESH):
        if not refresh >= 0.0:
            raise ValueError(f"refresh must be >= 0 s, got {refresh!r}")
        self.refresh = float(refresh)
        self._last: Optional[RequestKey] = None
        self._state_after: Optional[int] = None
        self._called_at = 0.0
        self.dropped = 0

    def should_call(self, key: RequestKey, controller_state: Optional[int], now: float) -> bool:
        """True if this request must reach the Mega. ``controller_state`` is the latest
        ardu_status state (None before the first)."""
        repeat = (self.refresh > 0.0 and key == self._last and not key[0] & (RESET | ESTOP)
                  and controller_state is not None and controller_state == self._state_after
                  and now - self._called_at < self.refresh)
        self.dropped += int(repeat)
        return not repeat

    def called(self, key: RequestKey, accepted: bool, state_after: Optional[int], now: float) -> None:
        """Record a call's outcome; a refused or failed call (accepted False) is never a reason
        to drop the next one."""
        if accepted:
            self._last, self._state_after, self._called_at = key, state_after, now
        else:
            self._last, self._state_after = None, None
