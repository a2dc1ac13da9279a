"""The serial port under the bridge: open, read, write, and reopen when the device comes back.

ROS-free; the node calls ``step(bridge)`` in its loop. A port that fails to open, or fails on a
read or write (USB replug, a closed pty), is closed and retried every ``reconnect_period``; the
bridge is told through ``connected()`` / ``disconnected()``.
"""
import time

import serial


class SerialLink:
    def __init__(self, path, baud, *, reconnect_period=0.2, read_timeout=0.02, log=print,
                 open_port=None, clock=time.monotonic, sleep=time.sleep):
        self.path = path
        self.baud = baud
        self.reconnect_period = reconnect_period
        self.read_timeout = read_timeout
        self._log = log
        self._open_port = open_port or (lambda: serial.Serial(path, baud, timeout=read_timeout))
        self._clock = clock
        self._sleep = sleep
        self._port = None
        self._next_attempt = 0.0
        self._open_error = None
        self.opened = 0

    @property
    def is_open(self):
        return self._port is not None

    def write(self, data):
        port = self._port
        if port is None:
            raise OSError(f"{self.path} is not open")
        try:
            port.write(data)
        except (serial.SerialException, OSError, TypeError) as exc:
            raise OSError(f"{self.path}: {exc}") from exc

    def step(self, bridge):
        """Opens the port if needed, reads what arrived (up to read_timeout), and runs the bridge's time-outs."""
        if self._port is None:
            self._try_open(bridge)
        else:
            try:
                data = self._port.read(max(1, self._port.in_waiting))
            except (serial.SerialException, OSError, TypeError) as exc:
                self._lost(bridge, exc)
            else:
                if data:
                    bridge.receive(data)
        bridge.tick()

    def _try_open(self, bridge):
        now = self._clock()
        if now < self._next_attempt:
            self._sleep(min(self.read_timeout, self._next_attempt - now))
            return
        self._next_attempt = now + self.reconnect_period
        try:
            port = self._open_port()
        except (serial.SerialException, OSError, ValueError) as exc:
            if str(exc) != self._open_error:  # say it once, not every retry
                self._log(f"rosserial: cannot open {self.path}: {exc}; retrying every {self.reconnect_period} s")
                self._open_error = str(exc)
            return
        self._open_error = None
        self._port = port
        self.opened += 1
        self._log(f"rosserial: connected to {self.path} at {self.baud} baud")
        bridge.connected()

    def _lost(self, bridge, exc):
        self._log(f"rosserial: lost {self.path}: {exc}")
        self.close()
        bridge.disconnected()

    def close(self):
        port, self._port = self._port, None
        if port is not None:
            try:
                port.close()
            except (serial.SerialException, OSError):
                pass
