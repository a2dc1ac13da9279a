"""udev rules that give the robot's two boards stable names (/dev/rosshaun_mega,
/dev/rosshaun_nano) by USB serial number, so ttyUSB0/ttyACM0 swapping on boot cannot swap the
drive controller and the scanner (the thesis's setup.sh copied such rules by hand).
"""
import re
from dataclasses import dataclass
from typing import Dict

LINKS = {"mega": "rosshaun_mega", "nano": "rosshaun_nano"}


class UdevError(ValueError):
    """A device's USB attributes could not be read."""


@dataclass(frozen=True)
class UsbSerialDevice:
    vendor: str   # idVendor, 4 hex digits
    product: str  # idProduct, 4 hex digits
    serial: str   # the USB serial string


def parse_udevadm(text: str, device: str) -> UsbSerialDevice:
    """Read idVendor/idProduct/serial of the USB parent from ``udevadm info -a -n DEVICE``'s output
    (the first parent that has all three, which is the USB device, not the hub)."""
    block = {}
    for line in text.splitlines() + [""]:
        line = line.strip()
        if not line:
            if {"idVendor", "idProduct", "serial"} <= set(block):
                return UsbSerialDevice(block["idVendor"].lower(), block["idProduct"].lower(), block["serial"])
            block = {}
            continue
        m = re.match(r'ATTRS\{(idVendor|idProduct|serial)\}=="([^"]*)"', line)
        if m:
            block.setdefault(m.group(1), m.group(2))
    raise UdevError(f"{device}: no USB parent with idVendor, idProduct and serial in udevadm's output "
                    "(is it a USB serial adapter without a serial number?)")


def rules(devices: Dict[str, UsbSerialDevice], group: str = "dialout") -> str:
    """The rules file's text for ``{"mega": ..., "nano": ...}``."""
    lines = ["# Rosshaun: stable names for the Arduino boards, by USB serial number.",
             "# Written by rosshaun_bringup/robot/install_udev_rules; re-run it after changing a board."]
    for role in sorted(devices):
        if role not in LINKS:
            raise UdevError(f"unknown board {role!r}; expected one of {', '.join(sorted(LINKS))}")
        d = devices[role]
        if '"' in d.serial:
            raise UdevError(f"{role}: serial {d.serial!r} contains a quote")
        lines.append(f'SUBSYSTEM=="tty", ATTRS{{idVendor}}=="{d.vendor}", ATTRS{{idProduct}}=="{d.product}", '
                     f'ATTRS{{serial}}=="{d.serial}", SYMLINK+="{LINKS[role]}", GROUP="{group}", MODE="0660"')
    return "\n".join(lines) + "\n"
