"""Real-time pacing of the simulation: how many physics steps are due at a wall time.

Kept apart from the node so the arithmetic is tested without ROS. The pacer runs sim time at
``real_time_factor`` times wall time; if the machine cannot keep up for longer than
``max_lag`` wall seconds it drops the backlog (the run becomes slower than asked, never bursty).
"""


class Pacer:
    def __init__(self, real_time_factor: float, physics_dt: float, wall_now: float, sim_now: float = 0.0,
                 max_lag: float = 0.5):
        if not real_time_factor > 0:
            raise ValueError(f"real_time_factor must be > 0, got {real_time_factor!r}")
        self.rtf = float(real_time_factor)
        self.dt = float(physics_dt)
        self.max_lag = float(max_lag)
        self._wall0 = wall_now
        self._sim0 = sim_now
        self.dropped = 0.0      # sim seconds given up because the machine was too slow

    def steps_due(self, wall_now: float, sim_now: float) -> int:
        """Physics steps to run now to bring sim time up to the target."""
        target = self._sim0 + (wall_now - self._wall0) * self.rtf
        behind = target - sim_now
        if behind > self.max_lag * self.rtf:
            self.dropped += behind
            self._wall0, self._sim0 = wall_now, sim_now
            return 1
        return max(0, int(behind / self.dt + 1e-9))

    def wall_until_next(self, wall_now: float, sim_now: float) -> float:
        """Wall seconds to sleep until the next step is due (0 if it is due already)."""
        target_wall = self._wall0 + (sim_now + self.dt - self._sim0) / self.rtf
        return max(0.0, target_wall - wall_now)
