"""The sketch builds for the ATmega2560 with arduino-mk, from the same controller.cpp and
stepper_math.cpp the host tests use, and fits the board."""
import os
import re
import subprocess

SKETCH_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_sketch_builds_for_the_atmega2560_and_fits(tmp_path):
    obj = tmp_path / "obj"
    result = subprocess.run(
        ["make", "-C", SKETCH_DIR, f"OBJDIR={obj}", f"ROS_LIB_OUT={tmp_path / 'ros_lib'}",
         f"GENERATED_DIR={tmp_path / 'generated'}"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert result.returncode == 0, result.stdout[-4000:]
    assert (obj / "mega_.hex").exists() or list(obj.glob("*.hex")), "no firmware image"
    for name in ("controller.cpp.o", "stepper_math.cpp.o", "steppers.cpp.o", "srf02_bus.cpp.o", "mega.ino.o"):
        assert (obj / name).exists(), name
    own_warnings = [line for line in result.stdout.splitlines()
                    if "warning" in line and SKETCH_DIR in line]
    assert not own_warnings, own_warnings
    size = subprocess.run(["avr-size", "--mcu=atmega2560", "-C", "--format=avr", str(next(obj.glob("*.elf")))],
                          stdout=subprocess.PIPE, text=True, check=True).stdout
    data = int(re.search(r"Data:\s+(\d+) bytes", size).group(1))
    assert data < 0.6 * 8192, f"static RAM {data} bytes leaves too little stack on the 8 KB Mega"
