"""Linux joystick API (``/dev/input/jsX``) decoding and the joy node's axis/button state.

A js_event is 8 bytes, little-endian: ``u32 time [ms]``, ``s16 value``, ``u8 type``,
``u8 number`` (linux/joystick.h). Type bits: 0x01 button, 0x02 axis, 0x80 "initial state"
(sent once for every control when the device is opened).

Axis scaling follows ROS's ``joy`` node, so pads configured for joy behave the same here: the
deadzone is cut out of the middle and the rest rescaled to [-1, 1], and the sign is inverted
(pushing a stick up or right-to-left gives a positive value, as joy reports it).
"""
import struct
from dataclasses import dataclass
from typing import List, Tuple

JS_EVENT_BUTTON = 0x01
JS_EVENT_AXIS = 0x02
JS_EVENT_INIT = 0x80
_FORMAT = struct.Struct("<IhBB")
EVENT_SIZE = _FORMAT.size  # 8
AXIS_MAX = 32767.0


@dataclass(frozen=True)
class JsEvent:
    time_ms: int
    value: int
    type: int
    number: int

    @property
    def is_button(self) -> bool:
        return bool(self.type & JS_EVENT_BUTTON)

    @property
    def is_axis(self) -> bool:
        return bool(self.type & JS_EVENT_AXIS)

    @property
    def is_init(self) -> bool:
        return bool(self.type & JS_EVENT_INIT)

    def encode(self) -> bytes:
        return _FORMAT.pack(self.time_ms & 0xFFFFFFFF, self.value, self.type, self.number)


def decode_events(buffer: bytes) -> Tuple[List[JsEvent], bytes]:
    """Split ``buffer`` into whole js_events; returns them and the incomplete remainder."""
    whole = len(buffer) - len(buffer) % EVENT_SIZE
    events = [JsEvent(*_FORMAT.unpack_from(buffer, off)) for off in range(0, whole, EVENT_SIZE)]
    return events, bytes(buffer[whole:])


@dataclass(frozen=True)
class JoyParams:
    """Parameters of the joystick node, with joy's names and defaults."""

    dev: str = "/dev/input/js0"           # joystick device file
    deadzone: float = 0.05                # fraction of the axis range around 0 reported as 0 (joy clamps to 0..0.9)
    autorepeat_rate: float = 0.0          # [Hz] republish the last state at this rate while nothing changes; 0 = off
    coalesce_interval: float = 0.001      # [s] wait this long after an event for more before publishing
    reconnect_interval: float = 1.0       # [s] how often to retry opening a missing device (ours)

    @classmethod
    def from_params(cls, get):
        p = cls(**{name: get(name, getattr(cls, name)) for name in cls.__dataclass_fields__})
        if not isinstance(p.dev, str) or not p.dev:
            raise ValueError("~dev: must be a device path")
        if not 0.0 <= p.deadzone <= 0.9:
            raise ValueError(f"~deadzone: must be within 0..0.9 (joy's limit), got {p.deadzone}")
        if p.autorepeat_rate < 0:
            raise ValueError(f"~autorepeat_rate: must be >= 0, got {p.autorepeat_rate}")
        if p.coalesce_interval < 0:
            raise ValueError(f"~coalesce_interval: must be >= 0, got {p.coalesce_interval}")
        if p.reconnect_interval <= 0:
            raise ValueError(f"~reconnect_interval: must be > 0, got {p.reconnect_interval}")
        return p


def scale_axis(raw: int, deadzone: float) -> float:
    """Map a raw axis value (-32767..32767) to [-1, 1] with joy's deadzone and sign convention."""
    unscaled_deadzone = AXIS_MAX * deadzone
    scale = -1.0 / (1.0 - deadzone) / AXIS_MAX
    value = float(raw)
    if value > unscaled_deadzone:
        value -= unscaled_deadzone
    elif value < -unscaled_deadzone:
        value += unscaled_deadzone
    else:
        value = 0.0
    return max(-1.0, min(1.0, value * scale))


class JoystickState:
    """Axes and buttons of one pad, grown as events name new controls."""

    def __init__(self, deadzone: float = 0.05):
        self.deadzone = deadzone
        self.axes: List[float] = []
        self.buttons: List[int] = []

    def apply(self, event: JsEvent) -> bool:
        """Apply one event; True if the published state changed."""
        if event.is_axis:
            values, new = self.axes, scale_axis(event.value, self.deadzone)
        elif event.is_button:
            values, new = self.buttons, 1 if event.value else 0
        else:
            return False
        while len(values) <= event.number:
            values.append(0 if values is self.buttons else 0.0)
        changed = values[event.number] != new
        values[event.number] = new
        return changed

    def zero(self) -> None:
        """Everything released: what is published when the pad disappears, so the robot stops."""
        self.axes = [0.0] * len(self.axes)
        self.buttons = [0] * len(self.buttons)
