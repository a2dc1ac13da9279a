"""PS3 pad -> robot commands (the thesis's ps3_2_cmd, figure 4.13).

Joy axes and buttons in; out: a velocity (left stick), button *presses* turned into state
requests for state_mux (``ps3/{reset,start,estop,mow}``), mode switches for the launcher (L1
mapping, R1 mowing), ``save_pose`` (X) and ``save_maps`` (L2).

Dead-man behaviour: the velocity is zero whenever the stick is inside the deadzone, and the node
sends that zero once and then goes quiet, so that the velocity mux hands over to lower-priority
inputs (navigation) — a pad that kept sending zeros would block them forever.
"""
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

# The thesis's button numbers (ps3joy numbering: 0 select, 3 start, 8 L2, 9 R2, 10 L1, 11 R1,
# 12 triangle, 14 cross, 16 PS).
DEFAULT_BUTTONS = {
    "reset": 0,         # select: reset event (leaves ERROR once the e-switch is released)
    "start": 3,         # start: toggles driving (start / stop)
    "save_maps": 8,     # L2: save map and perimeter (mapping mode only)
    "mow": 9,           # R2: toggles the mow motor
    "mapping_mode": 10,  # L1: switch to mapping mode
    "mowing_mode": 11,  # R1: switch to mowing mode
    "estop": 12,        # triangle: software e-stop
    "save_pose": 14,    # cross (X): save the robot's position as the next field corner
}
DEFAULT_AXES = {"linear": 1, "angular": 0}  # left stick: up/down drives, left/right turns

STATE_BUTTONS = ("reset", "start", "mow", "estop")


@dataclass(frozen=True)
class PadConfig:
    """ps3_2_cmd parameters (one place for defaults and meaning)."""

    buttons: Dict[str, int] = field(default_factory=lambda: dict(DEFAULT_BUTTONS))  # action -> button index
    axes: Dict[str, int] = field(default_factory=lambda: dict(DEFAULT_AXES))        # linear/angular -> axis index
    scale_linear: float = 0.3     # [m/s] at full stick
    scale_angular: float = 1.0    # [rad/s] at full stick
    stick_deadzone: float = 0.05  # |axis| below this counts as released (on top of the joy node's deadzone)
    joy_timeout: float = 0.5      # [s] no Joy message for this long: send zero velocity once

    @classmethod
    def from_params(cls, get):
        buttons = dict(DEFAULT_BUTTONS)
        buttons.update(get("buttons", {}) or {})
        axes = dict(DEFAULT_AXES)
        axes.update(get("axes", {}) or {})
        cfg = cls(buttons=buttons, axes=axes, scale_linear=get("scale_linear", cls.scale_linear),
                  scale_angular=get("scale_angular", cls.scale_angular),
                  stick_deadzone=get("stick_deadzone", cls.stick_deadzone), joy_timeout=get("joy_timeout", cls.joy_timeout))
        cfg.validate()
        return cfg

    def validate(self):
        unknown = set(self.buttons) - set(DEFAULT_BUTTONS)
        if unknown:
            raise ValueError(f"~buttons: unknown action(s) {', '.join(sorted(unknown))}; "
                             f"known: {', '.join(sorted(DEFAULT_BUTTONS))}")
        for table, name in ((self.buttons, "buttons"), (self.axes, "axes")):
            for action, index in table.items():
                if isinstance(index, bool) or not isinstance(index, int) or index < 0:
                    raise ValueError(f"~{name}/{action}: must be an index >= 0, got {index!r}")
        if set(self.axes) != set(DEFAULT_AXES):
            raise ValueError("~axes: needs exactly 'linear' and 'angular'")
        if len(set(self.buttons.values())) != len(self.buttons):
            raise ValueError("~buttons: two actions share one button")
        if not 0 <= self.stick_deadzone < 1:
            raise ValueError(f"~stick_deadzone: must be within [0, 1), got {self.stick_deadzone}")
        if self.joy_timeout <= 0:
            raise ValueError(f"~joy_timeout: must be > 0, got {self.joy_timeout}")


@dataclass
class PadOutput:
    """What one Joy message asks for. ``velocity`` is None when nothing should be sent."""

    velocity: Optional[Tuple[float, float]] = None          # (linear m/s, angular rad/s)
    states: List[Tuple[str, bool]] = field(default_factory=list)  # ("start", True), ...
    mode: Optional[str] = None                              # "mapping" or "mowing"
    save_pose: bool = False
    save_maps: bool = False


class Ps3Mapper:
    def __init__(self, config: PadConfig = PadConfig()):
        self.config = config
        self._previous: List[int] = []
        self._moving = False
        self.start = False
        self.mow = False

    def hardware_reset(self):
        """The controller was reset: it is idle with the blade off, so the toggles start over."""
        self.start = False
        self.mow = False

    def _pressed(self, buttons, action) -> bool:
        index = self.config.buttons[action]
        now = index < len(buttons) and bool(buttons[index])
        before = index < len(self._previous) and bool(self._previous[index])
        return now and not before

    def _axis(self, axes, name) -> float:
        index = self.config.axes[name]
        value = axes[index] if index < len(axes) else 0.0
        return 0.0 if abs(value) < self.config.stick_deadzone else value

    def update(self, axes, buttons) -> PadOutput:
        out = PadOutput()
        linear = self._axis(axes, "linear") * self.config.scale_linear
        angular = self._axis(axes, "angular") * self.config.scale_angular
        if linear or angular:
            out.velocity = (linear, angular)
            self._moving = True
        elif self._moving:
            out.velocity = (0.0, 0.0)  # released: stop once, then go quiet
            self._moving = False

        if self._pressed(buttons, "start"):
            self.start = not self.start
            out.states.append(("start", self.start))
            if not self.start:
                self.mow = False
        if self._pressed(buttons, "mow"):
            self.mow = not self.mow
            out.states.append(("mow", self.mow))
        if self._pressed(buttons, "estop"):
            self.start = self.mow = False
            out.states.append(("estop", True))
        if self._pressed(buttons, "reset"):
            out.states.append(("reset", True))
        if self._pressed(buttons, "mapping_mode"):
            out.mode = "mapping"
        if self._pressed(buttons, "mowing_mode"):
            out.mode = "mowing"
        out.save_pose = self._pressed(buttons, "save_pose")
        out.save_maps = self._pressed(buttons, "save_maps")
        self._previous = list(buttons)
        return out

    def timeout(self) -> Optional[Tuple[float, float]]:
        """No Joy for ``joy_timeout`` (pad gone): stop once if we were driving."""
        if self._moving:
            self._moving = False
            return (0.0, 0.0)
        return None
