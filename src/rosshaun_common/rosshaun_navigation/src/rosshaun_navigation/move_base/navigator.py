"""move_base's state machine without ROS: plan, control, recover, and say why when it gives up.

The node (or a benchmark) calls :meth:`Navigator.step` once per control cycle with the time, the
robot's pose in the global costmap's frame and in the local costmap's frame, and its velocity;
it returns the velocity to send and the goal's status. Sensor data go straight into the two
costmaps; the node refreshes them (``Costmap.update``) at their update_frequency.

States as in move_base: PLANNING -> CONTROLLING -> (CLEARING -> PLANNING ...). Recoveries run
when no plan is found for planner_patience, no safe velocity for controller_patience, or the
robot moves less than oscillation_distance in oscillation_timeout; in order: clear obstacles
beyond conservative_reset_dist, back off (reverse back_off_distance where the way back is free),
rotate in place, clear sensed obstacles beyond aggressive_reset_dist (all by default), rotate
again. A bumper contact marks the bumper bar's cells, backs off and re-plans. Every abort's text
names the trigger and what the recoveries did.

A goal straight behind the robot (farther than xy_goal_tolerance, at most
straight_reverse_max_distance, within straight_reverse_max_offset of its line, its yaw within
straight_reverse_max_yaw of the heading) is reached by backing straight up where the footprint's way back is free in the local costmap
(``StraightReverse``; the local planner only drives forward): a mowing plan's lane into a dead
end is backed out of along the same line. Should the way back become blocked, or the robot end
off the goal, the goal is planned for as any other.
"""
import enum
import math
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from .costmap import NO_INFORMATION, Costmap, Footprint
from .global_planner import GlobalPlanner, PlanningError
from .local_planner import DwaPlanner, StraightReverse, straight_reverse_distance, wrap
from .params import MoveBaseParams
from .recovery import BackOff, ClearCostmaps, OscillationDetector, RotateInPlace

MAX_BUMPER_CONTACTS = 3  # per goal; then the way is taken to be blocked for good


class GoalStatus(enum.Enum):
    IDLE = "idle"
    ACTIVE = "active"
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"


class State(enum.Enum):
    PLANNING = "planning"
    CONTROLLING = "controlling"
    CLEARING = "clearing"


@dataclass
class StepResult:
    v: float
    w: float
    status: GoalStatus
    text: str = ""
    replanned: bool = False     # a new global plan was made in this step


def relative_transform(pose_in_a, pose_in_b):
    """The 2D transform taking frame-a coordinates to frame-b ones, given one pose in both."""
    dyaw = pose_in_b[2] - pose_in_a[2]
    c, s = math.cos(dyaw), math.sin(dyaw)
    tx = pose_in_b[0] - (c * pose_in_a[0] - s * pose_in_a[1])
    ty = pose_in_b[1] - (s * pose_in_a[0] + c * pose_in_a[1])
    return c, s, tx, ty, dyaw


def transform_poses(poses, transform):
    c, s, tx, ty, dyaw = transform
    poses = np.asarray(poses, float)
    return np.column_stack([c * poses[:, 0] - s * poses[:, 1] + tx, s * poses[:, 0] + c * poses[:, 1] + ty,
                            poses[:, 2] + dyaw])


@dataclass
class _Goal:
    pose: tuple
    started: float
    last_valid_plan: float
    last_valid_control: float
    recovery_index: int = 0
    bumper_contacts: int = 0
    trigger: str = ""
    notes: List[str] = field(default_factory=list)
    reversing: Optional[bool] = None   # None: not yet decided; True: backing straight up to it


class Navigator:
    def __init__(self, params: MoveBaseParams, global_costmap: Costmap, local_costmap: Costmap,
                 planner: GlobalPlanner, controller: DwaPlanner, footprint: Footprint, logger=None,
                 throttled_logger=None):
        self.params = params
        self.global_costmap = global_costmap
        self.local_costmap = local_costmap
        self.planner = planner
        self.controller = controller
        self.footprint = footprint
        self.log = logger or (lambda msg: None)
        self.log_throttled = throttled_logger or (lambda msg: None)
        self.oscillation = OscillationDetector(params.oscillation_timeout, params.oscillation_distance)
        recoveries = [ClearCostmaps("conservative_reset", [global_costmap, local_costmap],
                                    params.conservative_reset_dist)]
        if params.back_off_distance > 0:
            # Facing a fence or a hedge the robot can neither drive on nor turn in place; a short
            # reverse (where the way back is free) gives the turn its room again.
            recoveries.append(BackOff("escape_back_off", local_costmap, params.back_off_distance,
                                      params.back_off_speed))
        if params.clearing_rotation_allowed:
            recoveries.append(RotateInPlace("rotate_recovery", local_costmap, params.rotation_speed))
        recoveries.append(ClearCostmaps("aggressive_reset", [global_costmap, local_costmap],
                                        params.aggressive_reset_dist))
        if params.clearing_rotation_allowed:
            recoveries.append(RotateInPlace("rotate_recovery", local_costmap, params.rotation_speed))
        self.recoveries = recoveries
        self.back_off = BackOff("back_off", local_costmap, params.back_off_distance, params.back_off_speed)
        self.reverse = StraightReverse(controller.params, params.straight_reverse_speed, controller.max_wheel_speed,
                                       2.0 * controller.half_track, controller.control_period)
        self.state = State.PLANNING
        self.status = GoalStatus.IDLE
        self.text = ""
        self.goal: Optional[_Goal] = None
        self.global_plan = np.zeros((0, 3))
        self.local_plan = np.zeros((0, 3))
        self._recovery = None
        self._bumper_pending = False
        self._last_plan_time = -math.inf
        self._plan_error = ""
        self._plan_error_static = False
        self._plan_failed = False
        self._replanning_round_block = False

    # --- goals -----------------------------------------------------------------------------------
    def set_goal(self, now, pose):
        """Start on a new goal (x, y, yaw) in the global frame; replaces any current one."""
        self.goal = _Goal(tuple(float(v) for v in pose), now, now, now)
        self.state = State.PLANNING
        self.status = GoalStatus.ACTIVE
        self.text = ""
        self._recovery = None
        self._last_plan_time = -math.inf
        self._plan_failed = False
        self._replanning_round_block = False
        self.controller.reset()
        self.oscillation.reset(now)

    def cancel(self):
        self._finish(GoalStatus.IDLE, "")

    def bumper_contact(self):
        """The bumper closed (edge): handled in the next step."""
        if self.status == GoalStatus.ACTIVE:
            self._bumper_pending = True

    def _finish(self, status, text):
        self.status = status
        self.text = text
        self.goal = None
        self._recovery = None
        self.global_plan = np.zeros((0, 3))
        self.local_plan = np.zeros((0, 3))
        self.controller.reset()
        self.state = State.PLANNING

    def _abort(self, why):
        notes = "; ".join(self.goal.notes) if self.goal.notes else "no recovery behaviour ran"
        self._finish(GoalStatus.ABORTED, f"{why}. Recoveries: {notes}.")
        self.log(f"move_base: aborted: {self.text}")

    # --- one control cycle -----------------------------------------------------------------------
    def step(self, now, global_pose, local_pose, velocity) -> StepResult:
        if self.goal is None:
            return StepResult(0.0, 0.0, self.status, self.text)
        goal = self.goal
        to_local = relative_transform(global_pose, local_pose)
        if self.oscillation.update(now, global_pose):
            goal.recovery_index = 0  # making progress again: recoveries start from the first

        if self._bumper_pending:
            self._bumper_pending = False
            goal.bumper_contacts += 1
            self._mark_bumper(global_pose, local_pose)
            if goal.bumper_contacts > MAX_BUMPER_CONTACTS:
                self._abort(f"Aborting: the bumper closed {goal.bumper_contacts} times on the way to the goal")
                return StepResult(0.0, 0.0, self.status, self.text)
            goal.trigger = "bumper contact"
            self._start_recovery(now, local_pose, self.back_off)

        if self.state == State.CLEARING:
            return self._step_recovery(now, local_pose)
        if goal.reversing is None:
            goal.reversing = self._reverse_leg_free(global_pose, local_pose)
        if goal.reversing:
            result = self._step_reverse(now, global_pose, local_pose, velocity)
            if result is not None:
                return result

        replanned = False
        period = 1.0 / self.params.planner_frequency if self.params.planner_frequency > 0 else 0.0
        due = period > 0 and now - self._last_plan_time >= period
        retry_due = not self._plan_failed or now - self._last_plan_time >= period
        if due and self.state == State.CONTROLLING and self._plan_still_clear(global_pose):
            # Keep a plan that is still free: re-planning from wherever the robot has drifted to
            # would move the lane with it, and the local planner could never pull back onto it.
            self._last_plan_time = now
            goal.last_valid_plan = now
        elif (self.state == State.PLANNING and retry_due) or due:
            # A failed plan is retried at planner_frequency, not every cycle: on a large map one
            # attempt costs far more than a control cycle.
            replanned = self._plan(now, global_pose, to_local)
        if not replanned and self._plan_failed and now - goal.last_valid_plan > self.params.planner_patience:
            if self._plan_error_static or self._static_map_blocks(global_pose):
                self._abort(f"Aborting: no valid plan for {self.params.planner_patience:.1f} s "
                            f"({self._plan_error}); the map alone blocks it, so clearing sensed obstacles "
                            f"cannot help")
                return StepResult(0.0, 0.0, self.status, self.text)
            return self._trigger(now, local_pose, f"no valid plan for {self.params.planner_patience:.1f} s "
                                                  f"({self._plan_error})")
        if not replanned and self.state == State.PLANNING:
            return StepResult(0.0, 0.0, self.status, self.text)

        if self.oscillation.oscillating(now):
            return self._trigger(now, local_pose, f"the robot moved less than {self.params.oscillation_distance:.2f} m "
                                                  f"in {self.params.oscillation_timeout:.1f} s (oscillation)")
        result = self.controller.compute(local_pose, velocity, self.local_costmap)
        if result.goal_reached:
            self._finish(GoalStatus.SUCCEEDED, "Goal reached.")
            return StepResult(0.0, 0.0, self.status, self.text, replanned)
        if result.command is None:
            self.local_plan = np.zeros((0, 3))
            self.log_throttled(f"move_base: no safe velocity command: {result.reason}")
            if now - goal.last_valid_control > self.params.controller_patience:
                return self._trigger(now, local_pose, f"no safe velocity command for "
                                                      f"{self.params.controller_patience:.1f} s ({result.reason})")
            if not self._plan_still_clear(global_pose):
                # The plan leads into a new obstacle: re-plan round it, still on the controller's
                # patience (a new plan into the same blockage must not restart it).
                self.state = State.PLANNING
                self._replanning_round_block = True
            return StepResult(0.0, 0.0, self.status, self.text, replanned)
        goal.last_valid_control = now
        self._replanning_round_block = False
        self.local_plan = result.command.trajectory
        return StepResult(result.command.v, result.command.w, self.status, self.text, replanned)

    def _reverse_leg_free(self, global_pose, local_pose) -> bool:
        p = self.params
        if p.straight_reverse_max_distance <= 0.0:
            return False
        distance = straight_reverse_distance(global_pose, self.goal.pose, p.straight_reverse_max_distance,
                                             p.straight_reverse_max_offset, p.straight_reverse_max_yaw)
        if distance is None or distance <= self.controller.params.xy_goal_tolerance:
            return False   # (within the tolerance the local planner only turns to the goal's yaw)
        if self.local_costmap.reversing_collides(local_pose, distance):
            self.log(f"move_base: the goal {distance:.2f} m straight behind: the way back is blocked, planning for it")
            return False
        self.global_plan = np.array([global_pose, self.goal.pose], float)
        self.log(f"move_base: the goal {distance:.2f} m straight behind: backing straight up to it")
        return True

    def _step_reverse(self, now, global_pose, local_pose, velocity) -> Optional[StepResult]:
        """One cycle backing up to the goal; None once that is over without reaching it (the
        goal is then planned for as any other)."""
        goal = self.goal
        remaining = self.reverse.remaining(global_pose, goal.pose)
        if remaining <= self.reverse.DONE:
            lp = self.controller.params
            dyaw = wrap(goal.pose[2] - global_pose[2])
            goal.reversing = False
            self.global_plan = np.zeros((0, 3))
            if (math.hypot(goal.pose[0] - global_pose[0], goal.pose[1] - global_pose[1]) <= lp.xy_goal_tolerance
                    and abs(dyaw) <= lp.yaw_goal_tolerance):
                self._finish(GoalStatus.SUCCEEDED, "Goal reached.")
                return StepResult(0.0, 0.0, self.status, self.text)
            return None
        if self.local_costmap.reversing_collides(local_pose, remaining):
            goal.reversing = False
            self.global_plan = np.zeros((0, 3))
            self.log(f"move_base: backing up to the goal, {remaining:.2f} m short: the way back is blocked, "
                     f"planning for it")
            return None
        v, w = self.reverse.compute(global_pose, velocity, goal.pose)
        goal.last_valid_plan = goal.last_valid_control = now
        self.local_plan = np.array([local_pose, (local_pose[0] - remaining * math.cos(local_pose[2]),
                                                 local_pose[1] - remaining * math.sin(local_pose[2]), local_pose[2])])
        return StepResult(v, w, self.status, self.text)

    def _plan(self, now, global_pose, to_local) -> bool:
        self._last_plan_time = now
        try:
            plan = self.planner.make_plan(self.global_costmap, global_pose[:2], self.goal.pose)
        except PlanningError as e:
            self._plan_error = str(e)
            self._plan_error_static = e.static
            self._plan_failed = True
            return False
        self._plan_failed = False
        self.goal.last_valid_plan = now
        self.global_plan = plan.poses
        self.controller.set_plan(transform_poses(plan.poses, to_local))
        if self.state == State.PLANNING and not self._replanning_round_block:
            self.goal.last_valid_control = now
        self.state = State.CONTROLLING
        return True

    def _plan_still_clear(self, global_pose) -> bool:
        """Whether the rest of the global plan (from its point nearest the robot) avoids every
        cell the planner would refuse."""
        plan = self.global_plan
        if not len(plan):
            return False
        nearest = int(np.argmin(np.hypot(plan[:, 0] - global_pose[0], plan[:, 1] - global_pose[1])))
        costmap = self.global_costmap
        xs, ys = plan[nearest:, 0], plan[nearest:, 1]
        blocked = costmap.blocked_on_the_way_out(xs, ys, costmap.escape_depth(global_pose[0], global_pose[1]))
        if not self.planner.params.allow_unknown:
            blocked |= costmap.cost_at(xs, ys) == NO_INFORMATION
        return not blocked.any()

    def _static_map_blocks(self, global_pose) -> bool:
        """Whether planning fails on the map's obstacles alone (recoveries cannot change those)."""
        try:
            self.planner.make_plan(self.global_costmap.static_only(), global_pose[:2], self.goal.pose)
        except PlanningError:
            return True
        return False

    def _mark_bumper(self, global_pose, local_pose):
        """Mark the bumper bar's width, one cell ahead of the footprint, in both costmaps."""
        front = max(p[0] for p in self.footprint.polygon)
        half = max(abs(p[1]) for p in self.footprint.polygon)
        for costmap, (x, y, yaw) in ((self.global_costmap, global_pose), (self.local_costmap, local_pose)):
            along = np.arange(-half, half + 1e-9, costmap.resolution / 2.0)
            ahead = front + costmap.resolution
            xs = x + math.cos(yaw) * ahead - math.sin(yaw) * along
            ys = y + math.sin(yaw) * ahead + math.cos(yaw) * along
            costmap.mark_points(xs, ys)
            costmap.update()

    def _trigger(self, now, local_pose, why) -> StepResult:
        goal = self.goal
        if not self.params.recovery_behavior_enabled:
            self._abort(f"Aborting: {why}; recovery behaviours are disabled")
            return StepResult(0.0, 0.0, self.status, self.text)
        if goal.recovery_index >= len(self.recoveries):
            self._abort(f"Aborting: {why}, even after every recovery behaviour")
            return StepResult(0.0, 0.0, self.status, self.text)
        goal.trigger = why
        recovery = self.recoveries[goal.recovery_index]
        goal.recovery_index += 1
        self._start_recovery(now, local_pose, recovery)
        return self._step_recovery(now, local_pose)

    def _start_recovery(self, now, local_pose, recovery):
        self.log(f"move_base: {self.goal.trigger}: running {recovery.name}")
        self._recovery = recovery
        recovery.start(now, local_pose)
        self.state = State.CLEARING
        self.local_plan = np.zeros((0, 3))

    def _step_recovery(self, now, local_pose) -> StepResult:
        step = self._recovery.step(now, local_pose)
        if not step.done:
            return StepResult(step.v, step.w, self.status, self.text)
        self.goal.notes.append(f"{self._recovery.name} after {self.goal.trigger}: {step.note}")
        self._recovery = None
        self.state = State.PLANNING
        self._plan_failed = False   # plan again at once: the recovery may have opened a way
        self._replanning_round_block = False
        self.goal.last_valid_plan = now
        self.goal.last_valid_control = now
        self.oscillation.reset(now)
        return StepResult(0.0, 0.0, self.status, self.text)
