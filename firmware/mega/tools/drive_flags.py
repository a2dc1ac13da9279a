#!/usr/bin/env python3
"""Prints the compiler flags of the drive's step geometry from robot.yaml (the one place for it):
-DMOTOR_STEPS_PER_REV=S -DMICROSTEPS=M -DGEAR_RATIO=delta."""
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))
MODULE = os.path.join(HERE, "..", "..", "..", "src", "rosshaun_common", "rosshaun_description", "src",
                      "rosshaun_description", "dimensions.py")


def main():
    spec = importlib.util.spec_from_file_location("robot_dimensions", MODULE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    drive = module.load_dimensions(os.path.join(os.path.dirname(MODULE), "..", "..", "config", "robot.yaml")).drive
    print(f"-DMOTOR_STEPS_PER_REV={drive.motor_steps_per_rev}.0f -DMICROSTEPS={drive.microsteps}.0f "
          f"-DGEAR_RATIO={drive.gear_ratio!r}f")


if __name__ == "__main__":
    main()
