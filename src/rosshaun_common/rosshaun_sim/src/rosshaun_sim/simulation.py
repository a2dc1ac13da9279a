"""The simulation: world, robot, grass raster, sensors and devices stepped on simulated time.

::

    sim = Simulation(load_world("small_lawn"), seed=1)
    sim.set_wheel_speeds(2.0, 2.0)      # rad/s, left and right
    sim.blade_on = True
    sim.run_for(5.0)                    # seconds of sim time
    sim.robot.pose, sim.time, sim.robot.bumper_closed, sim.grass.covered_fraction(...)
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .grass import GrassRaster
from .robot import Robot, RobotNoise
from .world import Pose2D, World


@dataclass(frozen=True)
class SimConfig:
    physics_dt: float = 0.01          # physics step [s]; <= 0.02 so collisions are not tunnelled
    grass_resolution: float = 0.05    # grass raster cell [m]
    climb_height: float = 0.03        # obstacles up to this height are driven over [m]
    robot_noise: RobotNoise = field(default_factory=RobotNoise)
    wetness: float = None             # overrides the world's environment.wetness when set (0..1)

    def validate(self):
        if not 0 < self.physics_dt <= 0.02:
            raise ValueError(f"SimConfig.physics_dt: must be in (0, 0.02] s, got {self.physics_dt!r}")
        if not self.grass_resolution > 0:
            raise ValueError(f"SimConfig.grass_resolution: must be > 0, got {self.grass_resolution!r}")
        if self.wetness is not None and not 0.0 <= self.wetness <= 1.0:
            raise ValueError(f"SimConfig.wetness: must be in [0, 1], got {self.wetness!r}")
        self.robot_noise.validate()


class Simulation:
    """Holds the world, the robot, the grass raster, the sensor models and the devices, and
    advances them on simulated time ``time`` [s] in steps of ``config.physics_dt``.

    ``seed`` seeds one numpy Generator from which every random part (wheel radii, slip, sensor
    noise) draws, so a run is reproducible.
    """

    def __init__(self, world: World, dims=None, config: SimConfig = SimConfig(), seed: int = 0,
                 start: Pose2D = None):
        from rosshaun_description.dimensions import load_dimensions

        config.validate()
        self.world = world
        self.dims = dims if dims is not None else load_dimensions()
        self.config = config
        self.rng = np.random.default_rng(seed)
        self.time = 0.0
        self.wetness = world.environment.wetness if config.wetness is None else config.wetness
        start = start or world.start_pose
        self.robot = Robot(self.dims, world.geometry, start, config.robot_noise, self.rng,
                           wetness=self.wetness, climb_height=config.climb_height)
        if self.robot.collides(start):
            raise ValueError(f"{world.source}: start_pose ({start.x}, {start.y}) puts the robot inside an obstacle")
        self.grass = GrassRaster(world.bounds(margin=1.0), config.grass_resolution)
        self._blade_on = False
        self.devices = []
        self._step_hooks = []
        self.path = [(0.0, start.x, start.y, start.yaw)]
        self._path_every = 0.1
        self._next_path_time = self._path_every
        from .sensors import SensorSuite

        self.sensors = SensorSuite(self)

    # --------------------------------------------------------------------------------- control
    def set_wheel_speeds(self, left: float, right: float):
        """Command wheel angular velocities [rad/s] (positive = forward)."""
        self.robot.set_wheel_speeds(left, right)

    @property
    def blade_on(self) -> bool:
        return self._blade_on

    @blade_on.setter
    def blade_on(self, on: bool):
        if not on:
            self.grass.lift()
        self._blade_on = bool(on)

    def cutter_center(self):
        """(x, y) of the blade disc centre in the map frame [m]."""
        p, c = self.robot.pose, self.dims.cutter
        cs, sn = math.cos(p.yaw), math.sin(p.yaw)
        return p.x + cs * c.x - sn * c.y, p.y + sn * c.x + cs * c.y

    def add_step_hook(self, hook):
        """Call ``hook(sim)`` after every physics step (devices use it via :meth:`add_device`)."""
        self._step_hooks.append(hook)

    def add_device(self, device):
        """Attach a device (see ``rosshaun_sim.devices``): stepped after every physics step."""
        self.devices.append(device)

    # -------------------------------------------------------------------------------- stepping
    def step(self):
        """One physics step of ``config.physics_dt`` seconds."""
        dt = self.config.physics_dt
        self.robot.step(dt)
        self.time += dt
        self.sensors.step(dt)
        if self._blade_on:
            x, y = self.cutter_center()
            self.grass.cut_sweep(x, y, 0.5 * self.dims.cutter.diameter)
        if self.time >= self._next_path_time:
            p = self.robot.pose
            self.path.append((self.time, p.x, p.y, p.yaw))
            self._next_path_time += self._path_every
        for hook in self._step_hooks:
            hook(self)
        for device in self.devices:
            device.step(self.time)

    def run_for(self, seconds: float):
        """Advance by ``seconds`` of sim time (rounded to whole physics steps)."""
        for _ in range(int(round(seconds / self.config.physics_dt))):
            self.step()

    def run_until(self, time: float):
        while self.time + 0.5 * self.config.physics_dt < time:
            self.step()

    def lawn_coverage(self) -> float:
        """Fraction of all lawn area (minus no-go areas) the blade has cut."""
        if not self.world.lawns:
            return 0.0
        mask = getattr(self, "_lawn_mask", None)
        if mask is None:
            mask = np.zeros_like(self.grass.cut)
            for lawn in self.world.lawns:
                mask |= self.grass.polygon_mask(lawn.polygon)
            for area in self.world.no_go:
                mask &= ~self.grass.polygon_mask(area.polygon)
            self._lawn_mask = mask
        total = np.count_nonzero(mask)
        return float(np.count_nonzero(self.grass.cut & mask)) / total if total else 0.0
