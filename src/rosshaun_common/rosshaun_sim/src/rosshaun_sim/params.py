"""The simulator node's parameters: the one place for their names, defaults, units and ranges.

The package README's parameter table is copied from here. ``from_params(get)`` takes a getter
``get(name, default)`` (``rospy.get_param`` with the ``~`` prefix in the node) and raises
``ValueError`` naming the parameter.
"""
import math
from dataclasses import dataclass, field
from typing import Dict


@dataclass(frozen=True)
class SimulatorParams:
    world: str = "garden_default"        # built-in world name or path to a world YAML
    real_time_factor: float = 1.0        # sim seconds per wall second (1 for rviz, 10+ headless)
    seed: int = 0                        # seeds every random part of the simulation
    physics_dt: float = 0.01             # physics step [s sim]
    clock_step: float = 0.02             # sim time between /clock messages [s] (README: why not finer)
    ground_truth_rate: float = 50.0      # /ground_truth/odom and sim/bumper rate [Hz sim]
    coverage_period: float = 1.0         # sim/grass_coverage period [s sim]
    noise: bool = True                   # drive error model on (false: ideal kinematics)
    wetness: float = -1.0                # grass wetness 0..1; -1: the world's value
    imu_yaw_jumps: bool = False          # the thesis's IMU yaw jumps while the motors run
    test_command_timeout: float = 0.5    # wheels stop when sim/test/wheel_speeds is quiet this long [s sim]
    devices: Dict[str, dict] = field(default_factory=dict)   # emulator name -> options (may hold 'link')
    device_dir: str = "/tmp/rosshaun"    # default symlink directory: <device_dir>/<name>
    true_map: str = ""                   # if set, write the true occupancy map to this basename at start
    render_on_exit: str = ""             # if set, write a PNG of the run here at shutdown

    @classmethod
    def from_params(cls, get) -> "SimulatorParams":
        d = cls()

        def number(name, lo, hi, integer=False, open_lo=False):
            value = get(name, getattr(d, name))
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"parameter ~{name}: expected a number, got {value!r}")
            if integer and int(value) != value:
                raise ValueError(f"parameter ~{name}: expected a whole number, got {value!r}")
            if value < lo or value > hi or (open_lo and value == lo):
                raise ValueError(f"parameter ~{name}: must be in {'(' if open_lo else '['}{lo}, {hi}], got {value!r}")
            return int(value) if integer else float(value)

        def flag(name):
            value = get(name, getattr(d, name))
            if not isinstance(value, bool):
                raise ValueError(f"parameter ~{name}: expected true or false, got {value!r}")
            return value

        def text(name):
            value = get(name, getattr(d, name))
            if not isinstance(value, str):
                raise ValueError(f"parameter ~{name}: expected a string, got {value!r}")
            return value

        devices = get("devices", {})
        if isinstance(devices, (list, tuple)):
            devices = {name: {} for name in devices}
        if not isinstance(devices, dict) or not all(isinstance(v, dict) for v in devices.values()):
            raise ValueError(f"parameter ~devices: expected a list of names or a mapping name -> options, got {devices!r}")
        wetness = number("wetness", -1.0, 1.0)
        if -1.0 < wetness < 0.0:
            raise ValueError(f"parameter ~wetness: must be -1 (the world's) or in [0, 1], got {wetness!r}")
        params = cls(world=text("world"), real_time_factor=number("real_time_factor", 0.0, 1000.0, open_lo=True),
                     seed=number("seed", 0, 2 ** 32 - 1, integer=True),
                     physics_dt=number("physics_dt", 0.0, 0.02, open_lo=True),
                     clock_step=number("clock_step", 0.0, 1.0, open_lo=True),
                     ground_truth_rate=number("ground_truth_rate", 0.0, 1000.0, open_lo=True),
                     coverage_period=number("coverage_period", 0.0, 3600.0, open_lo=True),
                     noise=flag("noise"), wetness=wetness, imu_yaw_jumps=flag("imu_yaw_jumps"),
                     test_command_timeout=number("test_command_timeout", 0.0, 60.0, open_lo=True),
                     devices={str(k): dict(v) for k, v in devices.items()}, device_dir=text("device_dir"),
                     true_map=text("true_map"), render_on_exit=text("render_on_exit"))
        if params.clock_step < params.physics_dt:
            raise ValueError(f"parameter ~clock_step: must be >= ~physics_dt ({params.physics_dt}), got {params.clock_step}")
        return params
