"""Parameters of the serial_node: the one place for their names, defaults, ranges and meaning."""
from dataclasses import dataclass

from .bridge import BridgeConfig


@dataclass(frozen=True)
class SerialNodeConfig:
    port: str = "/dev/ttyACM0"       # serial device; the Mega's USB serial (rosserial_python: /dev/ttyUSB0)
    baud: int = 57600                # line rate [bit/s], as rosserial_python
    sync_timeout: float = 15.0       # [s] without a time request before topics are requested again
    frame_timeout: float = 0.5       # [s] of silence mid-frame before the partial frame is dropped
    service_timeout: float = 10.0    # [s] a ROS caller waits for the device's service response
    request_retry: float = 1.0       # [s] between topic requests, until the device's answer is complete and repeats
    reconnect_period: float = 0.2    # [s] between attempts to reopen a lost port
    diagnostics_period: float = 1.0  # [s] between link diagnostics on /diagnostics

    @classmethod
    def from_params(cls, get):
        """``get(name, default)`` reads private parameters (``rospy.get_param("~" + name, default)``)."""
        defaults = cls()
        values = {name: get(name, getattr(defaults, name)) for name in cls.__dataclass_fields__}
        if not isinstance(values["port"], str) or not values["port"]:
            raise ValueError(f"parameter ~port must be a non-empty string, got {values['port']!r}")
        baud = values["baud"]
        if isinstance(baud, str) and baud.strip().isdigit():  # rosserial_python takes int(baud) too
            baud = int(baud)
        if isinstance(baud, bool) or not isinstance(baud, int) or baud <= 0:
            raise ValueError(f"parameter ~baud must be a positive integer, got {values['baud']!r}")
        values["baud"] = baud
        for name in ("sync_timeout", "frame_timeout", "service_timeout", "request_retry", "reconnect_period",
                     "diagnostics_period"):
            value = values[name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                raise ValueError(f"parameter ~{name} must be a number > 0, got {value!r}")
            values[name] = float(value)
        return cls(**values)

    def bridge_config(self):
        return BridgeConfig(sync_timeout=self.sync_timeout, frame_timeout=self.frame_timeout,
                            service_timeout=self.service_timeout, request_retry=self.request_retry)
