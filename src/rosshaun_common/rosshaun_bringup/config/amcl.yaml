# amcl for the 3sd scanner in a saved map: the filter rosshaun_navigation's bench/amcl measured
# (likelihood field, 60 beams, diff-corrected odometry), but without random-particle recovery
# (amcl's own default): mowing starts from a known pose, and on a small fenced lawn the slow,
# smeared scans of a turn on the spot made the recovery throw the estimate across the lawn.
# Global localization stays available as the global_localization service. Defaults and
# meanings: rosshaun_navigation README, amcl table.
use_map_topic: true
laser_model_type: likelihood_field_prob
laser_max_beams: 60
laser_sigma_hit: 0.2
laser_z_hit: 0.95
laser_z_rand: 0.05
odom_model_type: diff-corrected
odom_alpha1: 0.05
odom_alpha2: 0.01
odom_alpha3: 0.02
odom_alpha4: 0.01
min_particles: 500
max_particles: 5000
resample_interval: 1
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0
update_min_d: 0.2
update_min_a: 0.5236
