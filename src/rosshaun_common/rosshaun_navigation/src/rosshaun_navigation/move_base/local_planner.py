"""Dynamic window local planner for a differential drive (dwa_local_planner's scoring).

Each cycle samples (v, w) pairs reachable within one control period under acc_lim_x /
acc_lim_theta and the wheels' speed limit, simulates each for sim_time, drops those whose
footprint meets a lethal cell, and scores the rest as dwa_local_planner does (lengths in cells):

    path_distance_bias * (distance of the end point and of the forward point from the plan)
  + goal_distance_bias * (distance of the end point and of the forward point from the local goal)
  + occdist_scale      * (highest cost under the trajectory's centre line)

Distances to the plan are measured to the plan's segments, not to cells, so a straight lane is
followed to millimetres rather than to half a cell. A heading error to the plan above
``max_heading_error`` is first turned away in place; inside xy_goal_tolerance the planner only
turns to the goal's yaw (latched with latch_xy_goal_tolerance), slowing as the error shrinks so
it does not rock back and forth about the goal yaw.
"""
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .costmap import NO_INFORMATION, Costmap
from .params import LocalPlannerParams


@dataclass(frozen=True)
class Command:
    v: float                       # m/s
    w: float                       # rad/s
    trajectory: np.ndarray         # K x 3 poses the command is expected to drive (the local plan)


@dataclass(frozen=True)
class ControlResult:
    command: Optional[Command]     # None: no safe command found (every trajectory collides)
    goal_reached: bool = False
    reason: str = ""


def wrap(angle):
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def distance_to_polyline(points, polyline):
    """Distance of each of ``points`` (N x 2) from the polyline (M x 2, M >= 1)."""
    points = np.asarray(points, float).reshape(-1, 2)
    if len(polyline) == 1:
        return np.hypot(*(points - polyline[0]).T)
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    denom = np.maximum((ab * ab).sum(axis=1), 1e-12)
    ap = points[:, None, :] - a[None, :, :]
    t = np.clip((ap * ab[None]).sum(axis=2) / denom[None], 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1)).min(axis=1)


class DwaPlanner:
    def __init__(self, params: LocalPlannerParams, max_wheel_speed: float, wheel_separation: float,
                 control_period: float):
        """``max_wheel_speed`` is the wheels' top rim speed [m/s]: |v| + |w| * separation / 2 stays below it."""
        self.params = params
        self.max_wheel_speed = max_wheel_speed
        self.half_track = wheel_separation / 2.0
        self.control_period = control_period
        self.plan = np.zeros((0, 3))
        self._progress = 0
        self._xy_latched = False
        self._turn_direction = 0.0

    def set_plan(self, poses):
        """A new global plan (N x 3 in the local costmap's frame); keeps the goal latch only if the
        goal did not move."""
        poses = np.asarray(poses, float).reshape(-1, 3)
        same_goal = len(self.plan) and np.allclose(poses[-1], self.plan[-1])
        self.plan = poses
        self._progress = 0
        self._turn_direction = 0.0
        if not same_goal:
            self._xy_latched = False

    def reset(self):
        self.plan = np.zeros((0, 3))
        self._progress = 0
        self._xy_latched = False
        self._turn_direction = 0.0

    # --- plan handling ---------------------------------------------------------------------------
    def _local_segment(self, x, y):
        """Plan points from the nearest ahead of the robot up to the lookahead, and the local goal."""
        xy = self.plan[:, :2]
        window = xy[self._progress:self._progress + 400]
        d = np.hypot(window[:, 0] - x, window[:, 1] - y)
        nearest = self._progress + int(np.argmin(d))
        if self.params.prune_plan:
            self._progress = nearest
        seg = xy[nearest:]
        steps = np.hypot(*np.diff(seg, axis=0).T)
        along = np.concatenate([[0.0], np.cumsum(steps)])
        end = int(np.searchsorted(along, self.params.lookahead_distance, side="right"))
        local = seg[:max(end, 1) + 1] if end < len(seg) else seg
        start = max(nearest - 1, 0)
        return np.vstack([xy[start:nearest], local]), local[-1], end >= len(seg)

    # --- control ---------------------------------------------------------------------------------
    def compute(self, pose, velocity, costmap: Costmap) -> ControlResult:
        """One control cycle from ``pose`` (x, y, yaw) and ``velocity`` (v, w) in the costmap frame."""
        p = self.params
        if not len(self.plan):
            return ControlResult(None, reason="no plan")
        x, y, yaw = pose
        v0, w0 = velocity
        gx, gy, gyaw = self.plan[-1]
        goal_dist = math.hypot(gx - x, gy - y)
        if goal_dist <= p.xy_goal_tolerance and p.latch_xy_goal_tolerance:
            self._xy_latched = True
        if goal_dist <= p.xy_goal_tolerance or self._xy_latched:
            err = wrap(gyaw - yaw)
            if abs(err) <= p.yaw_goal_tolerance:
                self._turn_direction = 0.0
                if abs(v0) < 1e-3 and abs(w0) < 1e-3:
                    return ControlResult(Command(0.0, 0.0, np.array([pose])), goal_reached=True)
                return ControlResult(self._stop(pose, velocity))
            return self._turn_towards(pose, velocity, err, costmap)

        path, local_goal, goal_in_window = self._local_segment(x, y)
        heading = math.atan2(local_goal[1] - y, local_goal[0] - x)
        if len(path) >= 2:
            # Aim along the plan a little ahead rather than at the lookahead point.
            ahead = path[min(len(path) - 1, 2 + int(0.3 / max(costmap.resolution, 1e-3)))]
            if math.hypot(ahead[0] - x, ahead[1] - y) > 0.05:
                heading = math.atan2(ahead[1] - y, ahead[0] - x)
        heading_error = wrap(heading - yaw)
        if abs(heading_error) > p.max_heading_error and abs(v0) < 0.05:
            return self._turn_towards(pose, velocity, heading_error, costmap)

        self._turn_direction = 0.0
        vs, ws = self._window(v0, w0, goal_dist if goal_in_window else math.inf)
        trajectories = self._simulate(pose, vs, ws)
        collides = costmap.footprint_collides(trajectories.reshape(-1, 3)).reshape(trajectories.shape[:2]).any(axis=1)
        centre_costs = costmap.cost_at(trajectories[..., 0], trajectories[..., 1])
        # From closed cells (an estimate strayed into a keepout area) only no deeper in.
        unsafe = costmap.blocked_on_the_way_out(trajectories[..., 0], trajectories[..., 1], costmap.escape_depth(x, y))
        # Turning on the spot is left to the explicit turns above: a window that only allows
        # standing or turning here means the way along the plan is blocked.
        moving = np.abs(vs) > 1e-6
        valid = ~collides & ~unsafe.any(axis=1) & moving
        if not valid.any():
            return ControlResult(None, reason="every moving trajectory of the dynamic window collides")

        res = costmap.resolution
        end = trajectories[:, -1]
        # Near the goal the forward point would overshoot it and reward standing still (dwa
        # drops its alignment terms there too): shorten it to what is left of the plan.
        forward = min(p.forward_point_distance, max(goal_dist - p.xy_goal_tolerance, 0.0) / 2.0) \
            if goal_in_window else p.forward_point_distance
        fwd = end[:, :2] + forward * np.column_stack([np.cos(end[:, 2]), np.sin(end[:, 2])])
        if goal_in_window:
            # The final goal: score the trajectory's closest approach, not its end, so the robot
            # does not creep towards the goal at the speed that ends sim_time exactly on it (the
            # braking limit in the window keeps it from overshooting). A trajectory that reaches
            # the goal (within xy_goal_tolerance, on its way: not at its start) is scored up to
            # its closest approach only: the robot brakes there, it will not drive on at constant
            # speed past the plan's end (else every goal in the window, a chained line goal
            # 0.45 m ahead included, slows it from afar). One that only moves away from a goal
            # behind the robot is scored by its end, as any other.
            gaps = np.hypot(trajectories[..., 0] - local_goal[0], trajectories[..., 1] - local_goal[1])
            nearest = gaps.argmin(axis=1)
            approach = gaps[np.arange(len(gaps)), nearest]
            passes = (nearest > 0) & (nearest < trajectories.shape[1] - 1) & (approach <= p.xy_goal_tolerance)
            end = np.where(passes[:, None], trajectories[np.arange(len(gaps)), nearest], end)
            fwd = np.where(passes[:, None], end[:, :2], fwd)
            goal_cost = 2.0 * approach
        else:
            goal_cost = np.hypot(*(end[:, :2] - local_goal).T) + np.hypot(*(fwd - local_goal).T)
        path_cost = distance_to_polyline(end[:, :2], path) + distance_to_polyline(fwd, path)
        occ = np.where(centre_costs == NO_INFORMATION, 0, centre_costs).max(axis=1)
        score = (p.path_distance_bias * path_cost / res + p.goal_distance_bias * goal_cost / res
                 + p.occdist_scale * occ - 1e-3 * vs)   # the last term: of equals, the faster
        score[~valid] = np.inf
        best = int(np.argmin(score))
        return ControlResult(Command(float(vs[best]), float(ws[best]), trajectories[best]))

    def _window(self, v0, w0, dist_to_goal):
        p = self.params
        dt = self.control_period
        v_hi = min(p.max_vel_x, v0 + p.acc_lim_x * dt)
        v_lo = max(p.min_vel_x, v0 - p.acc_lim_x * dt)
        # Brake in time for the goal: v <= sqrt(2 a d).
        v_hi = min(v_hi, max(math.sqrt(2.0 * p.acc_lim_x * max(dist_to_goal, 0.0)), 0.05))
        v_lo = min(v_lo, v_hi)
        w_hi = min(p.max_vel_theta, w0 + p.acc_lim_theta * dt)
        w_lo = max(-p.max_vel_theta, w0 - p.acc_lim_theta * dt)
        if w_lo > w_hi:
            w_lo = w_hi = max(-p.max_vel_theta, min(p.max_vel_theta, 0.0))
        v_samples = np.unique(np.linspace(v_lo, v_hi, p.vx_samples)) if p.vx_samples > 1 else np.array([v_hi])
        w_samples = np.linspace(w_lo, w_hi, p.vth_samples) if p.vth_samples > 1 else np.array([0.0])
        if w_lo <= 0.0 <= w_hi:
            w_samples = np.unique(np.append(w_samples, 0.0))
        vv, ww = np.meshgrid(v_samples, w_samples, indexing="ij")
        vv, ww = vv.ravel(), ww.ravel()
        ok = np.abs(vv) + np.abs(ww) * self.half_track <= self.max_wheel_speed + 1e-9
        if not ok.any():
            ok = np.abs(vv) == np.abs(vv).min()
        return vv[ok], ww[ok]

    def _simulate(self, pose, vs, ws):
        """Poses along each (v, w) for sim_time, every sim_granularity metres (or 0.1 rad)."""
        p = self.params
        reach = max(float(np.abs(vs).max()) * p.sim_time, 1e-6)
        turn = float(np.abs(ws).max()) * p.sim_time
        n = max(2, int(math.ceil(max(reach / p.sim_granularity, turn / 0.1))) + 1)
        t = np.linspace(0.0, p.sim_time, n)[None, :]
        x0, y0, th0 = pose
        v, w = vs[:, None], ws[:, None]
        th = th0 + w * t
        straight = np.abs(w) < 1e-9
        safe_w = np.where(straight, 1.0, w)
        xs = np.where(straight, x0 + v * t * math.cos(th0), x0 + v / safe_w * (np.sin(th) - math.sin(th0)))
        ys = np.where(straight, y0 + v * t * math.sin(th0), y0 - v / safe_w * (np.cos(th) - math.cos(th0)))
        return np.stack([xs, ys, th], axis=2)

    def _stop(self, pose, velocity):
        v0, w0 = velocity
        dt, p = self.control_period, self.params
        v = math.copysign(max(abs(v0) - p.acc_lim_x * dt, 0.0), v0)
        w = math.copysign(max(abs(w0) - p.acc_lim_theta * dt, 0.0), w0)
        return Command(v, w, np.array([pose]))

    def _turn_towards(self, pose, velocity, error, costmap: Costmap) -> ControlResult:
        """Turn in place towards ``error`` (rad): the speed that still stops in time, at least
        min_in_place_vel_theta, within the acceleration limit. The short way first; where that
        sweeps the footprint over an obstacle (the nose close to a fence), the long way round,
        and a turn once begun keeps its direction so the two do not alternate."""
        p = self.params
        v0, w0 = velocity
        dt = self.control_period
        x, y, yaw = pose
        preferred = self._turn_direction or math.copysign(1.0, error)
        for direction in (preferred, -preferred):
            extent = abs(error) if direction * error > 0 else 2.0 * math.pi - abs(error)
            steps = np.linspace(0.0, min(extent, math.pi / 2), 8)
            sweep = np.column_stack([np.full(8, x), np.full(8, y), yaw + direction * steps])
            if not costmap.footprint_collides(sweep).any():
                break
        else:
            self._turn_direction = 0.0
            return ControlResult(None, reason="turning in place towards the plan would hit an obstacle either way")
        self._turn_direction = direction
        w_stop = math.sqrt(2.0 * p.acc_lim_theta * 0.8 * extent)
        target = direction * max(min(p.max_vel_theta, w_stop, extent / dt), min(p.min_in_place_vel_theta, extent / dt))
        w = max(w0 - p.acc_lim_theta * dt, min(w0 + p.acc_lim_theta * dt, target))
        v = math.copysign(max(abs(v0) - p.acc_lim_x * dt, 0.0), v0)
        return ControlResult(Command(v, w, sweep))


def straight_reverse_distance(pose, goal, max_distance, max_offset, max_yaw) -> Optional[float]:
    """How far ``goal`` (x, y, yaw) lies straight behind ``pose``: its distance if it is at most
    ``max_distance`` behind, at most ``max_offset`` beside the robot's line and its yaw within
    ``max_yaw`` of the heading, else None (a goal this close also lies behind)."""
    x, y, yaw = pose
    gx, gy, gyaw = goal
    c, s = math.cos(yaw), math.sin(yaw)
    along = (gx - x) * c + (gy - y) * s
    beside = -(gx - x) * s + (gy - y) * c
    if not (-max_distance <= along < 0.0) or abs(beside) > max_offset or abs(wrap(gyaw - yaw)) > max_yaw:
        return None
    return -along


class StraightReverse:
    """Backs the robot straight up to a goal behind it, keeping its heading: the way out of a
    lane driven into a dead end, where it cannot turn. The line is the goal's heading through
    the goal; the controller holds the robot on it (heading and lateral feedback) at up to
    ``speed`` within acc_lim_x and the wheels' limit, and brakes to stop on the goal."""

    K_HEADING = 2.0    # [1/s] heading error to yaw rate
    K_LATERAL = 2.0    # [rad/m] lateral error to the heading that steers back onto the line
    MAX_STEER = 0.3    # [rad] largest such heading
    CREEP = 0.02       # [m/s] added to the braking speed, so the last millimetres do not take forever
    DONE = 0.005       # [m] the goal counts as reached this far short of it along the line

    def __init__(self, params: LocalPlannerParams, speed: float, max_wheel_speed: float, wheel_separation: float,
                 control_period: float):
        self.params = params
        self.speed = speed
        self.max_wheel_speed = max_wheel_speed
        self.half_track = wheel_separation / 2.0
        self.control_period = control_period

    def remaining(self, pose, goal) -> float:
        """How far the robot still has to back up along the line (negative once past the goal)."""
        gx, gy, gyaw = goal
        return (pose[0] - gx) * math.cos(gyaw) + (pose[1] - gy) * math.sin(gyaw)

    def compute(self, pose, velocity, goal):
        """(v, w) for one control cycle: v <= 0."""
        p = self.params
        gx, gy, gyaw = goal
        x, y, yaw = pose
        remaining = self.remaining(pose, goal)
        lateral = -(x - gx) * math.sin(gyaw) + (y - gy) * math.cos(gyaw)
        # backing up, a heading turned towards +lateral moves the robot to -lateral
        steer = max(-self.MAX_STEER, min(self.MAX_STEER, self.K_LATERAL * lateral))
        w = self.K_HEADING * wrap(gyaw + steer - yaw)
        w = max(-p.max_vel_theta, min(p.max_vel_theta, w))
        # braking at half acc_lim_x, so the stop is made within the limit despite the control period
        brake = math.sqrt(p.acc_lim_x * max(0.0, remaining)) + self.CREEP
        speed = max(0.0, min(self.speed, brake, self.max_wheel_speed - abs(w) * self.half_track))
        v0 = velocity[0]
        step = p.acc_lim_x * self.control_period
        return min(max(-speed, v0 - step), v0 + step), w
