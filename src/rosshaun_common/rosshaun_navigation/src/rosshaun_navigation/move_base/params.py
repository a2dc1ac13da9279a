"""Every parameter of our move_base, with its default, unit, range and meaning, in one place.

Names are move_base's, costmap_2d's, navfn's and dwa_local_planner's so their documentation
applies. Namespaces as in a move_base configuration: ``~planner_frequency``,
``~global_costmap/inflation_radius``, ``~local_costmap/width``, ``~DWAPlannerROS/max_vel_x``,
``~NavfnROS/default_tolerance``. Each ``from_params(get)`` takes ``get(name, default)`` with the
name relative to that namespace and raises :class:`ParameterError` naming the parameter.

Precedence: these code defaults < ``config/move_base.yaml`` < bringup YAML < launch arguments.
"""
import math
from dataclasses import dataclass, fields
from typing import Optional, Tuple

from rosshaun_description.dimensions import RobotDimensions, load_dimensions


class ParameterError(ValueError):
    """A parameter has a bad value; the message names it."""


def _read(cls, get, prefix, checks):
    """Read every field of dataclass ``cls`` through ``get`` and validate it with ``checks``."""
    values = {}
    defaults = cls()
    for f in fields(cls):
        default = getattr(defaults, f.name)
        raw = get(f.name, default)
        name = prefix + f.name
        try:
            if isinstance(default, bool):
                if not isinstance(raw, bool):
                    raise TypeError
                value = raw
            elif isinstance(default, int):
                if isinstance(raw, bool) or int(raw) != raw:
                    raise TypeError
                value = int(raw)
            elif isinstance(default, float):
                if isinstance(raw, bool):
                    raise TypeError
                value = float(raw)
            else:
                value = raw
        except (TypeError, ValueError):
            raise ParameterError(f"{name}: expected {type(default).__name__}, got {raw!r}") from None
        if isinstance(value, float) and not math.isfinite(value):
            raise ParameterError(f"{name}: must be finite, got {raw!r}")
        check = checks.get(f.name)
        if check is not None and not check[0](value):
            raise ParameterError(f"{name}: {check[1]}, got {value!r}")
        values[f.name] = value
    return cls(**values)


_NONNEG = (lambda v: v >= 0, "must be >= 0")
_POS = (lambda v: v > 0, "must be > 0")


@dataclass(frozen=True)
class MoveBaseParams:
    """move_base's own parameters (http://wiki.ros.org/move_base)."""

    planner_frequency: float = 1.0            # Hz; rate the plan is checked against the costmap (re-planned if blocked); 0 = only when the controller fails
    controller_frequency: float = 10.0        # Hz; control loop rate
    planner_patience: float = 5.0             # s without a valid plan before recoveries start
    controller_patience: float = 5.0          # s without a valid velocity command before recoveries start
    oscillation_timeout: float = 15.0         # s to move oscillation_distance before recoveries start; 0 disables
    oscillation_distance: float = 0.3         # m the robot must move to count as progress (turning in place is none)
    recovery_behavior_enabled: bool = True    # run recoveries; if false, abort when patience runs out
    clearing_rotation_allowed: bool = True    # allow the rotate-in-place recoveries
    conservative_reset_dist: float = 3.0      # m; the first recovery clears obstacles farther than this
    aggressive_reset_dist: float = 0.0        # m; the later clearing recovery clears sensed obstacles farther than this (0: all; stale marks behind the scanner's field of view would otherwise block every turn)
    shutdown_costmaps: bool = False           # stop costmap updates while there is no goal
    back_off_distance: float = 0.25           # m driven backwards after a bumper contact
    back_off_speed: float = 0.08              # m/s for the back-off
    rotation_speed: float = 0.6               # rad/s for the rotate recovery
    straight_reverse_max_distance: float = 3.0  # m; a goal at most this far (beyond xy_goal_tolerance) straight behind the robot, facing its heading, is reached by backing straight up where the way back is free (a lane into a dead end, backed out of); 0 disables
    straight_reverse_max_offset: float = 0.1  # m; how far the goal may lie beside the robot's line for that
    straight_reverse_max_yaw: float = 0.2     # rad; how far the goal's yaw may differ from the robot's heading for that
    straight_reverse_speed: float = 0.15      # m/s backing up on that leg
    global_frame: str = "map"                 # frame of the global costmap, the goals and the plans
    robot_base_frame: str = "base_link"       # the robot's frame (TF)

    @classmethod
    def from_params(cls, get, prefix="~"):
        return _read(cls, get, prefix, {
            "planner_frequency": _NONNEG, "controller_frequency": _POS, "planner_patience": _NONNEG,
            "controller_patience": _NONNEG, "oscillation_timeout": _NONNEG, "oscillation_distance": _NONNEG,
            "conservative_reset_dist": _NONNEG, "aggressive_reset_dist": _NONNEG, "back_off_distance": _NONNEG, "back_off_speed": _POS,
            "rotation_speed": _POS, "straight_reverse_max_distance": _NONNEG, "straight_reverse_max_offset": _NONNEG,
            "straight_reverse_max_yaw": _NONNEG, "straight_reverse_speed": _POS,
        })


@dataclass(frozen=True)
class CostmapParams:
    """costmap_2d parameters (flat, pre-layer names; http://wiki.ros.org/costmap_2d)."""

    global_frame: str = "map"                 # the costmap's frame (the local one may use odom)
    robot_base_frame: str = "base_link"       # the robot's frame (TF)
    rolling_window: bool = False              # true: a window of width x height centred on the robot
    width: float = 4.0                        # m; rolling window only (a static costmap takes the map's size)
    height: float = 4.0                       # m
    resolution: float = 0.05                  # m/cell; rolling window only (a static costmap takes the map's)
    static_map: bool = True                   # include the map's obstacles (static layer)
    track_unknown_space: bool = False         # keep the map's unknown cells as NO_INFORMATION
    lethal_cost_threshold: int = 65           # map occupancy (0..100) from which a cell is an obstacle
    obstacle_range: float = 2.5               # m; scan hits up to this range are marked
    raytrace_range: float = 3.0               # m; scan rays clear free space up to this range
    confirm_range: float = 1.1                # m; scan hits farther than this mark only when the next scan hits the same cell again
    footprint_clearing_enabled: bool = True   # clear sensed obstacles under the robot's footprint every update
    mark_decay_time: float = 0.0              # s; a scan or SRF02 mark no sensor has marked again for this long is dropped (0: kept until a ray clears it, costmap_2d's way)
    mark_single_ray_hits: bool = False        # mark a scan hit no neighbouring ray confirms (false: drop single-ray echoes)
    inflation_radius: float = 0.55            # m; costs fall off out to this distance from obstacles
    cost_scaling_factor: float = 10.0         # 1/m; exponential fall-off of the inflated cost
    robot_radius: float = 0.0                 # m; > 0 = circular robot of this radius instead of the footprint
    footprint_padding: float = 0.01           # m added around the footprint
    range_obstacle_range: float = 1.0         # m; SRF02 echoes up to this range are marked
    range_clear_range: float = 1.5            # m; SRF02 cones clear free space up to this range (or the echo)
    range_explained_window: float = 0.15      # m; an SRF02 echo this close to a map or scan obstacle in its cone marks nothing (0: always mark)
    range_confirmations: int = 2              # consecutive SRF02 echoes within range_confirm_window before marking
    range_confirm_window: float = 0.1         # m; how close those echoes must agree (droplet echoes do not)
    update_frequency: float = 5.0             # Hz; rate the costmap is re-inflated and published
    publish_frequency: float = 1.0            # Hz; rate the costmap is published for rviz
    keepout_topic: str = ""                   # nav_msgs/OccupancyGrid mask (latched; Nav2's keepout filter): where it holds keepout_threshold or more the robot's centre may not go; "" = no mask
    keepout_threshold: int = 50               # mask value (0..100) from which a cell is kept out; unknown (-1) cells are not
    escape_distance: float = 1.0              # m; a robot whose centre stands at most this deep in cells closed to it (kept out, or inflated within the inscribed radius) may leave them by the shortest way: the planners let it cross closed cells no deeper than it stands (0: only the inscribed radius round the start)

    @classmethod
    def from_params(cls, get, prefix="~costmap/"):
        return _read(cls, get, prefix, {
            "width": _POS, "height": _POS, "resolution": _POS,
            "lethal_cost_threshold": (lambda v: 1 <= v <= 100, "must be in 1..100"),
            "obstacle_range": _NONNEG, "raytrace_range": _NONNEG, "confirm_range": _NONNEG, "inflation_radius": _NONNEG,
            "mark_decay_time": _NONNEG,
            "cost_scaling_factor": _NONNEG, "robot_radius": _NONNEG, "footprint_padding": _NONNEG,
            "range_obstacle_range": _NONNEG, "range_clear_range": _NONNEG, "range_confirm_window": _NONNEG,
            "range_explained_window": _NONNEG,
            "range_confirmations": (lambda v: v >= 1, "must be >= 1"),
            "update_frequency": _POS, "publish_frequency": _NONNEG, "escape_distance": _NONNEG,
            "keepout_threshold": (lambda v: 1 <= v <= 100, "must be in 1..100"),
        })


# The local costmap's defaults where they differ from the global one's (read with
# ``CostmapParams.from_params(lambda n, d: get(n, LOCAL_COSTMAP_DEFAULTS.get(n, d)))``).
LOCAL_COSTMAP_DEFAULTS = {"rolling_window": True, "global_frame": "map", "update_frequency": 10.0,
                          "publish_frequency": 2.0}


@dataclass(frozen=True)
class PlannerParams:
    """Global planner parameters (navfn's names; http://wiki.ros.org/navfn)."""

    default_tolerance: float = 0.3            # m; a goal in an obstacle is moved to the nearest free cell within this
    allow_unknown: bool = True                # plan through NO_INFORMATION cells
    neutral_cost: float = 50.0                # cost of a free cell step (navfn's COST_NEUTRAL)
    cost_factor: float = 0.8                  # weight of the inflated cost per step (navfn's COST_FACTOR)

    @classmethod
    def from_params(cls, get, prefix="~NavfnROS/"):
        return _read(cls, get, prefix, {"default_tolerance": _NONNEG, "neutral_cost": _POS, "cost_factor": _NONNEG})


@dataclass(frozen=True)
class LocalPlannerParams:
    """Dynamic window local planner (dwa_local_planner's names; http://wiki.ros.org/dwa_local_planner)."""

    max_vel_x: float = 0.3                    # m/s
    min_vel_x: float = 0.0                    # m/s; < 0 allows driving backwards
    max_vel_theta: float = 1.0                # rad/s
    min_in_place_vel_theta: float = 0.2       # rad/s; slowest useful turn in place
    acc_lim_x: float = 0.5                    # m/s^2
    acc_lim_theta: float = 1.5                # rad/s^2
    sim_time: float = 1.5                     # s each sampled trajectory is simulated
    sim_granularity: float = 0.05             # m between collision checks along a trajectory
    vx_samples: int = 7                       # linear velocity samples
    vth_samples: int = 41                     # angular velocity samples
    xy_goal_tolerance: float = 0.1            # m
    yaw_goal_tolerance: float = 0.1           # rad
    latch_xy_goal_tolerance: bool = True      # once inside xy tolerance, only rotate (no re-approach)
    path_distance_bias: float = 32.0          # weight of the trajectory's distance from the plan
    goal_distance_bias: float = 20.0          # weight of its distance from the local goal
    occdist_scale: float = 0.02               # weight of the highest costmap cost along it
    forward_point_distance: float = 0.325     # m; point ahead of the robot scored for alignment with the plan
    lookahead_distance: float = 1.0           # m along the plan to the local goal
    max_heading_error: float = 0.8            # rad; a larger error to the plan is first turned away in place
    prune_plan: bool = True                   # drop plan points the robot has passed

    @classmethod
    def from_params(cls, get, prefix="~DWAPlannerROS/"):
        params = _read(cls, get, prefix, {
            "max_vel_x": _POS, "max_vel_theta": _POS, "min_in_place_vel_theta": _NONNEG, "acc_lim_x": _POS,
            "acc_lim_theta": _POS, "sim_time": _POS, "sim_granularity": _POS,
            "vx_samples": (lambda v: v >= 1, "must be >= 1"), "vth_samples": (lambda v: v >= 1, "must be >= 1"),
            "xy_goal_tolerance": _POS, "yaw_goal_tolerance": _POS, "path_distance_bias": _NONNEG,
            "goal_distance_bias": _NONNEG, "occdist_scale": _NONNEG, "forward_point_distance": _NONNEG,
            "lookahead_distance": _POS, "max_heading_error": _POS,
        })
        if params.min_vel_x > params.max_vel_x:
            raise ParameterError(f"{prefix}min_vel_x: must not exceed max_vel_x ({params.max_vel_x})")
        return params


def footprint_from_dimensions(dims: Optional[RobotDimensions] = None) -> Tuple[Tuple[float, float], ...]:
    """The robot's outline in base_link: the chassis box, reaching forward to the bumper bar and
    out to the wheels' outer faces."""
    dims = dims or load_dimensions()
    c, d = dims.chassis, dims.drive
    rear = c.x - c.length / 2.0
    front = max(c.x + c.length / 2.0, dims.bumper.x)
    half = max(c.width / 2.0, (d.wheel_separation + d.wheel_width) / 2.0, dims.bumper.width / 2.0)
    return ((front, half), (front, -half), (rear, -half), (rear, half))
