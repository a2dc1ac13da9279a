"""amcl's parameters: one place for each name, type, unit, default and meaning.

Names and defaults are amcl's (http://wiki.ros.org/amcl), so its documentation applies; the
parameters below the ``# beyond amcl`` marker are ours. ``AmclParams.from_params(get)`` reads
them through ``get(name, default)`` (e.g. ``lambda n, d: rospy.get_param("~" + n, d)``) and raises
``ParameterError`` naming the parameter when a value is out of range.
"""
import math
from dataclasses import dataclass, fields

LASER_MODELS = ("beam", "likelihood_field", "likelihood_field_prob")
ODOM_MODELS = ("diff", "diff-corrected")


class ParameterError(ValueError):
    """A parameter is out of range; the message names it."""


# name: (default, description). The README's parameter table is written from this list.
PARAMETERS = {
    "min_particles": (100, "lower bound of the KLD-adapted particle count"),
    "max_particles": (5000, "upper bound of the KLD-adapted particle count"),
    "kld_err": (0.01, "KLD sampling: maximum error between true and estimated distribution"),
    "kld_z": (0.99, "KLD sampling: upper standard normal quantile for (1 - p), p the error probability"),
    "update_min_d": (0.2, "translation (m) before a filter update"),
    "update_min_a": (math.pi / 6.0, "rotation (rad) before a filter update"),
    "resample_interval": (2, "filter updates between resamplings"),
    "transform_tolerance": (0.1, "s the published map->odom transform is post-dated"),
    "recovery_alpha_slow": (0.0, "decay rate of the slow average weight w_slow (0 disables recovery)"),
    "recovery_alpha_fast": (0.0, "decay rate of the fast average weight w_fast (0 disables recovery)"),
    "initial_pose_x": (0.0, "initial pose mean x (m), global frame"),
    "initial_pose_y": (0.0, "initial pose mean y (m), global frame"),
    "initial_pose_a": (0.0, "initial pose mean yaw (rad), global frame"),
    "initial_cov_xx": (0.5 * 0.5, "initial pose covariance x*x (m^2)"),
    "initial_cov_yy": (0.5 * 0.5, "initial pose covariance y*y (m^2)"),
    "initial_cov_aa": ((math.pi / 12.0) ** 2, "initial pose covariance yaw*yaw (rad^2)"),
    "gui_publish_rate": (-1.0, "Hz particlecloud is published at most (-1: every update)"),
    "save_pose_rate": (0.5, "Hz the last estimate is stored in ~initial_pose_* / ~initial_cov_* (-1: never)"),
    "use_map_topic": (False, "subscribe to map instead of calling the static_map service"),
    "first_map_only": (False, "use only the first map received, ignore later ones"),
    "laser_min_range": (-1.0, "m, shorter beams are dropped (-1: the scan's range_min)"),
    "laser_max_range": (-1.0, "m, beams at or beyond it are max-range readings (-1: the scan's range_max)"),
    "laser_max_beams": (30, "valid beams used per update, evenly spaced over the valid ones"),
    "laser_z_hit": (0.95, "mixture weight of the z_hit part"),
    "laser_z_short": (0.1, "mixture weight of the z_short part (beam model)"),
    "laser_z_max": (0.05, "mixture weight of the z_max part (beam model)"),
    "laser_z_rand": (0.05, "mixture weight of the z_rand part"),
    "laser_sigma_hit": (0.2, "m, standard deviation of the z_hit Gaussian"),
    "laser_lambda_short": (0.1, "exponential decay of the z_short part (beam model)"),
    "laser_likelihood_max_dist": (2.0, "m, distance transform is capped here (likelihood field models)"),
    "laser_model_type": ("likelihood_field", "beam, likelihood_field or likelihood_field_prob"),
    "odom_model_type": ("diff", "diff or diff-corrected"),
    "odom_alpha1": (0.2, "rotation noise from rotation"),
    "odom_alpha2": (0.2, "rotation noise from translation"),
    "odom_alpha3": (0.2, "translation noise from translation"),
    "odom_alpha4": (0.2, "translation noise from rotation"),
    "odom_frame_id": ("odom", "odometry frame"),
    "base_frame_id": ("base_link", "robot base frame"),
    "global_frame_id": ("map", "frame of the map and of the published estimate"),
    "tf_broadcast": (True, "publish the map->odom transform"),
    # beyond amcl
    "seed": (-1, "seed of the random generator (-1: from the OS); the same seed repeats a run"),
    "pose_jump_threshold": (0.5, "m, an estimate jumping further than this (after odometry) is logged with its cause"),
    "pose_jump_threshold_a": (math.pi / 4.0, "rad, a heading jump larger than this is logged with its cause"),
    "cluster_switch_ratio": (1.0, "the estimate stays with the cluster where odometry predicts the robot (within the pose jump thresholds) until another one weighs this many times more (1: the heaviest cluster, as amcl)"),
    "absolute_pose_timeout": (2.0, "s an absolute_pose fix is used for weighting and recovery seeding"),
    "absolute_pose_min_std": (0.05, "m, floor on the fix's position standard deviation"),
    "tf_publish_rate": (10.0, "Hz the last map->odom transform is re-published between updates, stamped now + "
                              "transform_tolerance, so that map->base_link follows odometry between the 3sd "
                              "scanner's sweeps 2 s apart (0: only with each scan, as amcl)"),
    "scan_fit_distance": (0.3, "m, a scan end point this close to an occupied map cell fits the map (~scan_fit)"),
    "scan_fit_min_points": (10, "end points a scan needs for ~scan_fit (fewer, e.g. on open lawn: NaN, unknown)"),
    "lost_fit": (0.0, "a scan whose ~scan_fit is below this does not fit the map; ~lost_scans of them in a row "
                      "spread the particles round the estimate (a local re-localization; 0 disables)"),
    "lost_scans": (3, "scans in a row that do not fit the map before the particles are spread"),
    "lost_spread_xy": (0.5, "m, standard deviation in x and y of the spread round the estimate"),
    "lost_spread_a": (0.35, "rad, standard deviation in yaw of the spread round the estimate"),
    "laser_likelihood_temperature": (1.0, "likelihood_field_prob: the product of the beams' likelihoods is raised "
                                          "to 1/this, as if this many beams of a sweep made one independent "
                                          "measurement (1: amcl's product)"),
}


@dataclass(frozen=True)
class AmclParams:
    min_particles: int = PARAMETERS["min_particles"][0]
    max_particles: int = PARAMETERS["max_particles"][0]
    kld_err: float = PARAMETERS["kld_err"][0]
    kld_z: float = PARAMETERS["kld_z"][0]
    update_min_d: float = PARAMETERS["update_min_d"][0]
    update_min_a: float = PARAMETERS["update_min_a"][0]
    resample_interval: int = PARAMETERS["resample_interval"][0]
    transform_tolerance: float = PARAMETERS["transform_tolerance"][0]
    recovery_alpha_slow: float = PARAMETERS["recovery_alpha_slow"][0]
    recovery_alpha_fast: float = PARAMETERS["recovery_alpha_fast"][0]
    initial_pose_x: float = PARAMETERS["initial_pose_x"][0]
    initial_pose_y: float = PARAMETERS["initial_pose_y"][0]
    initial_pose_a: float = PARAMETERS["initial_pose_a"][0]
    initial_cov_xx: float = PARAMETERS["initial_cov_xx"][0]
    initial_cov_yy: float = PARAMETERS["initial_cov_yy"][0]
    initial_cov_aa: float = PARAMETERS["initial_cov_aa"][0]
    gui_publish_rate: float = PARAMETERS["gui_publish_rate"][0]
    save_pose_rate: float = PARAMETERS["save_pose_rate"][0]
    use_map_topic: bool = PARAMETERS["use_map_topic"][0]
    first_map_only: bool = PARAMETERS["first_map_only"][0]
    laser_min_range: float = PARAMETERS["laser_min_range"][0]
    laser_max_range: float = PARAMETERS["laser_max_range"][0]
    laser_max_beams: int = PARAMETERS["laser_max_beams"][0]
    laser_z_hit: float = PARAMETERS["laser_z_hit"][0]
    laser_z_short: float = PARAMETERS["laser_z_short"][0]
    laser_z_max: float = PARAMETERS["laser_z_max"][0]
    laser_z_rand: float = PARAMETERS["laser_z_rand"][0]
    laser_sigma_hit: float = PARAMETERS["laser_sigma_hit"][0]
    laser_lambda_short: float = PARAMETERS["laser_lambda_short"][0]
    laser_likelihood_max_dist: float = PARAMETERS["laser_likelihood_max_dist"][0]
    laser_model_type: str = PARAMETERS["laser_model_type"][0]
    odom_model_type: str = PARAMETERS["odom_model_type"][0]
    odom_alpha1: float = PARAMETERS["odom_alpha1"][0]
    odom_alpha2: float = PARAMETERS["odom_alpha2"][0]
    odom_alpha3: float = PARAMETERS["odom_alpha3"][0]
    odom_alpha4: float = PARAMETERS["odom_alpha4"][0]
    odom_frame_id: str = PARAMETERS["odom_frame_id"][0]
    base_frame_id: str = PARAMETERS["base_frame_id"][0]
    global_frame_id: str = PARAMETERS["global_frame_id"][0]
    tf_broadcast: bool = PARAMETERS["tf_broadcast"][0]
    seed: int = PARAMETERS["seed"][0]
    pose_jump_threshold: float = PARAMETERS["pose_jump_threshold"][0]
    pose_jump_threshold_a: float = PARAMETERS["pose_jump_threshold_a"][0]
    cluster_switch_ratio: float = PARAMETERS["cluster_switch_ratio"][0]
    absolute_pose_timeout: float = PARAMETERS["absolute_pose_timeout"][0]
    absolute_pose_min_std: float = PARAMETERS["absolute_pose_min_std"][0]
    laser_likelihood_temperature: float = PARAMETERS["laser_likelihood_temperature"][0]
    scan_fit_distance: float = PARAMETERS["scan_fit_distance"][0]
    scan_fit_min_points: int = PARAMETERS["scan_fit_min_points"][0]
    lost_fit: float = PARAMETERS["lost_fit"][0]
    lost_scans: int = PARAMETERS["lost_scans"][0]
    lost_spread_xy: float = PARAMETERS["lost_spread_xy"][0]
    lost_spread_a: float = PARAMETERS["lost_spread_a"][0]
    tf_publish_rate: float = PARAMETERS["tf_publish_rate"][0]

    def __post_init__(self):
        def check(name, ok, what):
            if not ok:
                raise ParameterError(f"amcl parameter '{name}' = {getattr(self, name)!r}: {what}")

        check("min_particles", self.min_particles >= 1, "must be >= 1")
        check("max_particles", self.max_particles >= self.min_particles, "must be >= min_particles")
        check("kld_err", 0.0 < self.kld_err < 1.0, "must be in (0, 1)")
        check("kld_z", self.kld_z > 0.0, "must be > 0")
        check("update_min_d", self.update_min_d >= 0.0, "must be >= 0")
        check("update_min_a", self.update_min_a >= 0.0, "must be >= 0")
        check("resample_interval", self.resample_interval >= 1, "must be >= 1")
        check("transform_tolerance", self.transform_tolerance >= 0.0, "must be >= 0")
        check("tf_publish_rate", self.tf_publish_rate >= 0.0, "must be >= 0")
        check("recovery_alpha_slow", 0.0 <= self.recovery_alpha_slow <= 1.0, "must be in [0, 1]")
        check("recovery_alpha_fast", 0.0 <= self.recovery_alpha_fast <= 1.0, "must be in [0, 1]")
        check("recovery_alpha_fast",
              self.recovery_alpha_slow == 0.0 or self.recovery_alpha_slow < self.recovery_alpha_fast,
              "must be > recovery_alpha_slow (Listing 3.1 needs 0 <= alpha_slow < alpha_fast)")
        for name in ("initial_cov_xx", "initial_cov_yy", "initial_cov_aa"):
            check(name, getattr(self, name) >= 0.0, "must be >= 0")
        check("laser_max_beams", self.laser_max_beams >= 2, "must be >= 2")
        for name in ("laser_z_hit", "laser_z_short", "laser_z_max", "laser_z_rand"):
            check(name, getattr(self, name) >= 0.0, "must be >= 0")
        check("laser_sigma_hit", self.laser_sigma_hit > 0.0, "must be > 0")
        check("laser_lambda_short", self.laser_lambda_short > 0.0, "must be > 0")
        check("laser_likelihood_max_dist", self.laser_likelihood_max_dist > 0.0, "must be > 0")
        check("laser_model_type", self.laser_model_type in LASER_MODELS, f"must be one of {', '.join(LASER_MODELS)}")
        check("odom_model_type", self.odom_model_type in ODOM_MODELS, f"must be one of {', '.join(ODOM_MODELS)}")
        for name in ("odom_alpha1", "odom_alpha2", "odom_alpha3", "odom_alpha4"):
            check(name, getattr(self, name) >= 0.0, "must be >= 0")
        check("pose_jump_threshold", self.pose_jump_threshold > 0.0, "must be > 0")
        check("pose_jump_threshold_a", self.pose_jump_threshold_a > 0.0, "must be > 0")
        check("cluster_switch_ratio", self.cluster_switch_ratio >= 1.0, "must be >= 1")
        check("absolute_pose_timeout", self.absolute_pose_timeout > 0.0, "must be > 0")
        check("absolute_pose_min_std", self.absolute_pose_min_std > 0.0, "must be > 0")
        check("laser_likelihood_temperature", self.laser_likelihood_temperature >= 1.0, "must be >= 1")
        check("scan_fit_distance", self.scan_fit_distance > 0.0, "must be > 0")
        check("scan_fit_min_points", self.scan_fit_min_points >= 1, "must be >= 1")
        check("lost_fit", 0.0 <= self.lost_fit <= 1.0, "must be in [0, 1]")
        check("lost_scans", self.lost_scans >= 1, "must be >= 1")
        check("lost_spread_xy", self.lost_spread_xy > 0.0, "must be > 0")
        check("lost_spread_a", self.lost_spread_a > 0.0, "must be > 0")

    @classmethod
    def from_params(cls, get):
        """Read every parameter through ``get(name, default)``, converting to the field's type."""
        values = {}
        for f in fields(cls):
            default = PARAMETERS[f.name][0]
            raw = get(f.name, default)
            try:
                if isinstance(default, bool):
                    if not isinstance(raw, bool):
                        raise TypeError("expected true or false")
                    values[f.name] = raw
                else:
                    values[f.name] = type(default)(raw)
            except (TypeError, ValueError) as e:
                raise ParameterError(f"amcl parameter '{f.name}' = {raw!r}: {e}") from e
        return cls(**values)

    @property
    def odom_alphas(self):
        return (self.odom_alpha1, self.odom_alpha2, self.odom_alpha3, self.odom_alpha4)


def parameter_table():
    """The README's parameter table (markdown), written from PARAMETERS."""
    rows = ["| parameter | default | meaning |", "|---|---|---|"]
    for name, (default, text) in PARAMETERS.items():
        shown = f"{default:.6g}" if isinstance(default, float) else str(default).lower() if isinstance(default, bool) else str(default)
        rows.append(f"| `~{name}` | {shown} | {text} |")
    return "\n".join(rows)
