"""udev rules from udevadm's attribute walk: the USB parent's ids and serial, both boards."""
import pytest

from rosshaun_bringup.udev import UdevError, UsbSerialDevice, parse_udevadm, rules

# Shortened `udevadm info -a -n /dev/ttyACM0` of an Arduino Mega 2560 on a hub.
MEGA_WALK = """
  looking at device '/devices/platform/soc/usb1/1-1/1-1.3/1-1.3:1.0/tty/ttyACM0':
    KERNEL=="ttyACM0"
    SUBSYSTEM=="tty"

  looking at parent device '/devices/platform/soc/usb1/1-1/1-1.3':
    ATTRS{idProduct}=="0042"
    ATTRS{idVendor}=="2341"
    ATTRS{manufacturer}=="Arduino (www.arduino.cc)"
    ATTRS{serial}=="85735313233351F0D1A1"

  looking at parent device '/devices/platform/soc/usb1/1-1':
    ATTRS{idProduct}=="2514"
    ATTRS{idVendor}=="0424"
    ATTRS{serial}=="hub-serial"
"""
NO_SERIAL = """
  looking at parent device '/devices/usb1/1-1/1-1.2':
    ATTRS{idProduct}=="7523"
    ATTRS{idVendor}=="1a86"
"""


def test_usb_parent_not_the_hub():
    assert parse_udevadm(MEGA_WALK, "/dev/ttyACM0") == UsbSerialDevice("2341", "0042", "85735313233351F0D1A1")


def test_adapter_without_serial_is_explained():
    with pytest.raises(UdevError, match="/dev/ttyUSB0: no USB parent"):
        parse_udevadm(NO_SERIAL, "/dev/ttyUSB0")


def test_rules_name_both_boards():
    text = rules({"mega": UsbSerialDevice("2341", "0042", "AAA"), "nano": UsbSerialDevice("0403", "6001", "A9X")})
    lines = [l for l in text.splitlines() if l.startswith("SUBSYSTEM")]
    assert len(lines) == 2
    assert 'ATTRS{serial}=="AAA", SYMLINK+="rosshaun_mega"' in lines[0]
    assert 'ATTRS{idVendor}=="0403", ATTRS{idProduct}=="6001", ATTRS{serial}=="A9X", SYMLINK+="rosshaun_nano"' in lines[1]


def test_unknown_board_rejected():
    with pytest.raises(UdevError, match="unknown board"):
        rules({"uno": UsbSerialDevice("2341", "0043", "X")})
