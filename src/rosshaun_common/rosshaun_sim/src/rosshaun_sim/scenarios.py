"""Scripted driving on ground truth, for fidelity tests and benchmarks.

``drive_loop`` is a waypoint follower that steers by the true pose (a perfect localizer), so
the truth follows the planned route while dead reckoning from the issued steps drifts away.
"""
import math

from .robot import integrate_steps

# one loop about 0.75 m inside garden_default's lawn boundary, counter-clockwise, through the
# narrow passage between the shrub and the shed (48 m)
GARDEN_DEFAULT_LOOP = [(14.25, 0.75), (14.25, 6.25), (6.8, 6.25), (6.8, 11.25), (0.75, 11.25), (0.75, 0.75)]


def drive_loop(sim, waypoints, speed=0.3, turn_rate=0.6, wheel_accel=3.0, control_dt=0.05, timeout=600.0):
    """Drive through ``waypoints``; returns (odometry pose, travelled distance). Wheel speed
    changes are ramped at ``wheel_accel`` [rad/s^2], below the steppers' step-loss limit."""
    dims = sim.dims
    r, b = dims.drive.wheel_radius, dims.drive.wheel_separation
    odo = sim.robot.pose
    last_steps = sim.robot.issued_steps
    cmd = [0.0, 0.0]
    travelled = 0.0
    end = sim.time + timeout
    steps_per_control = int(round(control_dt / sim.config.physics_dt))
    for wx, wy in waypoints:
        while sim.time < end:
            p = sim.robot.pose
            dist = math.hypot(wx - p.x, wy - p.y)
            if dist < 0.1:
                break
            err = math.atan2(math.sin(math.atan2(wy - p.y, wx - p.x) - p.yaw),
                             math.cos(math.atan2(wy - p.y, wx - p.x) - p.yaw))
            if abs(err) > 0.25:
                v, w = 0.0, math.copysign(turn_rate, err)
            else:
                v, w = min(speed, 0.6 * dist + 0.05), 2.0 * err
            target = ((v - w * b / 2) / r, (v + w * b / 2) / r)
            step = wheel_accel * control_dt
            cmd = [c + max(-step, min(step, t - c)) for c, t in zip(cmd, target)]
            sim.set_wheel_speeds(*cmd)
            x0, y0 = p.x, p.y
            for _ in range(steps_per_control):
                sim.step()
            travelled += math.hypot(sim.robot.pose.x - x0, sim.robot.pose.y - y0)
            steps = sim.robot.issued_steps
            odo = integrate_steps(odo, steps[0] - last_steps[0], steps[1] - last_steps[1], dims)
            last_steps = steps
    sim.set_wheel_speeds(0.0, 0.0)
    return odo, travelled


def pose_error(truth, odo):
    dyaw = math.atan2(math.sin(truth.yaw - odo.yaw), math.cos(truth.yaw - odo.yaw))
    return math.hypot(truth.x - odo.x, truth.y - odo.y), abs(dyaw)
