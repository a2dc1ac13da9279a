"""Keyboard teleop core: keys -> velocity, stopping on release (the terminal's key repeat stops)
or after a timeout, as teleop_twist_keyboard does.

Terminals report key presses only; holding a key produces a stream of repeats. A key is taken as
released when no repeat came for ``key_timeout`` seconds; the robot then stops and the node goes
quiet so the velocity mux hands over.
"""
from dataclasses import dataclass
from typing import Optional, Tuple

HELP = """\
Rosshaun keyboard teleop -- hold a key to drive, release to stop.

        w            w/x : forward / backward
   a    s    d       a/d : turn left / right      q/e : forward + turn
        x            s or space : stop now
                     +/- : faster / slower (x1.1)     Ctrl-C : quit
"""

# key -> (linear sign, angular sign)
MOVES = {
    "w": (1, 0), "x": (-1, 0), "a": (0, 1), "d": (0, -1),
    "q": (1, 1), "e": (1, -1), "z": (-1, -1), "c": (-1, 1),
}
STOP_KEYS = {"s", " "}


@dataclass(frozen=True)
class KeyboardConfig:
    speed: float = 0.2          # [m/s] forward speed
    turn: float = 0.8           # [rad/s] turn rate
    max_speed: float = 0.5      # [m/s] cap for '+'
    max_turn: float = 2.0       # [rad/s] cap for '+'
    key_timeout: float = 0.6    # [s] no repeat for this long = key released (covers the repeat delay)

    @classmethod
    def from_params(cls, get):
        cfg = cls(**{name: float(get(name, getattr(cls, name))) for name in cls.__dataclass_fields__})
        for name in cls.__dataclass_fields__:
            if getattr(cfg, name) <= 0:
                raise ValueError(f"~{name}: must be > 0")
        return cfg


class KeyTeleop:
    def __init__(self, config: KeyboardConfig = KeyboardConfig()):
        self.config = config
        self.speed, self.turn = config.speed, config.turn
        self._command: Optional[Tuple[int, int]] = None
        self._last_key = None

    def key(self, char: str, now: float) -> Optional[Tuple[float, float]]:
        """A key arrived; returns the velocity to publish now, or None."""
        if char in MOVES:
            self._command = MOVES[char]
            self._last_key = now
            return self.velocity()
        if char in STOP_KEYS:
            return self._stop()
        if char in "+-":
            factor = 1.1 if char == "+" else 1 / 1.1
            self.speed = min(self.config.max_speed, self.speed * factor)
            self.turn = min(self.config.max_turn, self.turn * factor)
            return self.velocity() if self._command else None
        return None

    def velocity(self) -> Tuple[float, float]:
        lin, ang = self._command or (0, 0)
        return lin * self.speed, ang * self.turn

    def _stop(self):
        was_moving = self._command is not None
        self._command = None
        return (0.0, 0.0) if was_moving else None

    def tick(self, now: float) -> Optional[Tuple[float, float]]:
        """Called periodically: the held command to repeat, a final zero on release, or None."""
        if self._command is None:
            return None
        if now - self._last_key > self.config.key_timeout:
            return self._stop()
        return self.velocity()


# --- a PS3 pad on the keyboard, for people at the simulator without a pad ---------------------

PAD_HELP = """\
Rosshaun PS3 pad on the keyboard -- publishes sensor_msgs/Joy like a real pad.

  left stick   w/x forward/back, a/d turn (hold; release to centre)   s/space centre now
  buttons      1 reset (select)   2 start/stop (start)   3 mow motor (R2)   0 e-stop (triangle)
               p save position (X)   m save maps (L2)   l mapping mode (L1)   r mowing mode (R1)
  Ctrl-C quit
"""
PAD_BUTTON_KEYS = {"1": "reset", "2": "start", "3": "mow", "0": "estop", "p": "save_pose",
                   "m": "save_maps", "l": "mapping_mode", "r": "mowing_mode"}


class PadKeyboard:
    """Keys -> a Joy state (axes, buttons) laid out by a PadConfig's button/axis map.

    A button key produces a press (one state with the button down) followed by a release on the
    next tick, which is what ps3_2_cmd's edge detection needs.
    """

    def __init__(self, buttons, axes, key_timeout=0.6, n_axes=4, n_buttons=17):
        self.buttons_map, self.axes_map = dict(buttons), dict(axes)
        self.key_timeout = key_timeout
        self.axes = [0.0] * max(n_axes, max(self.axes_map.values()) + 1)
        self.buttons = [0] * max(n_buttons, max(self.buttons_map.values()) + 1)
        self._stick_key_at = None

    def key(self, char: str, now: float) -> bool:
        """Apply a key; True if the Joy state changed and should be published."""
        if char in MOVES and char in "wxad":
            lin, ang = MOVES[char]
            self.axes[self.axes_map["linear"]] = float(lin)
            self.axes[self.axes_map["angular"]] = float(ang)
            self._stick_key_at = now
            return True
        if char in STOP_KEYS:
            return self._centre()
        action = PAD_BUTTON_KEYS.get(char)
        if action is not None and action in self.buttons_map:
            self.buttons[self.buttons_map[action]] = 1
            return True
        return False

    def _centre(self) -> bool:
        changed = any(self.axes)
        self.axes = [0.0] * len(self.axes)
        self._stick_key_at = None
        return changed

    def tick(self, now: float) -> bool:
        """Release pressed buttons and a stick whose key stopped repeating; True if changed."""
        changed = any(self.buttons)
        self.buttons = [0] * len(self.buttons)
        if self._stick_key_at is not None and now - self._stick_key_at > self.key_timeout:
            changed = self._centre() or changed
        return changed
