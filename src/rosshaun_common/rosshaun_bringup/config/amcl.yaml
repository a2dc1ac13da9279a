# amcl for the 3sd scanner on a lawn, in a saved map (mowing mode). Measured by
# rosshaun_navigation's bench/amcl, case garden_lanes (mowing lanes in garden_default, this file
# loaded as it is). Defaults and meanings: rosshaun_navigation README, amcl table.
use_map_topic: true
# likelihood_field (amcl's default, 1 + sum pz^3), not likelihood_field_prob: on open grass the
# product over 60 beams put all weight on one particle per scan, and a few beams fitting a wrong
# feature turned the heading by 30-50 deg mid-lane (8 m off by the end); the tempered score keeps
# a spread cloud that the next scans correct.
laser_model_type: likelihood_field
laser_max_beams: 60
laser_sigma_hit: 0.2
laser_z_hit: 0.95
laser_z_rand: 0.05
# Odometry noise about three times the sim's measured dead-reckoning error per 2 s scan
# (translation 0.7 % of the distance, heading 0.0017 rad per 0.4 m straight, turns 5 % of the
# angle and 0.012 m): the earlier alphas (14 % of the distance) let the cloud spread along a fence,
# the one direction a lane beside it does not observe.
odom_model_type: diff-corrected
odom_alpha1: 0.01
odom_alpha2: 0.0002
odom_alpha3: 0.0005
odom_alpha4: 0.003
min_particles: 500
max_particles: 5000
resample_interval: 1
# Mowing starts where mapping started (the map origin, mowing.launch's initial_pose_*), known to a
# few centimetres: amcl's default initial covariance (0.5 m, 15 deg) let the first scan, which sees
# only the south fence, place the robot 1.9 m along it.
initial_cov_xx: 0.01
initial_cov_yy: 0.01
initial_cov_aa: 0.0076
# No random-particle recovery (amcl's own default): mowing starts from a known pose, and on a
# small fenced lawn the slow, smeared scans of a turn on the spot made the recovery throw the
# estimate across the lawn. Global localization stays available as the global_localization service.
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0
# every 2 s scan updates while driving (0.2-0.3 m/s moves 0.4-0.6 m per scan)
update_min_d: 0.2
update_min_a: 0.5236
# A cloud split in two (after bumper contacts and back-offs beside a tree in demo session 5,
# run 3) made amcl's heaviest-cluster estimate flip 5.15 m / 94.5 deg at weights 0.54 / 0.46, and
# the robot stayed lost for the rest of the mow: the estimate now stays where odometry predicts the
# robot until another cluster weighs three times as much.
cluster_switch_ratio: 3.0
# Lost robot: after 3 scans in a row with under half their end points within 0.3 m of the map's
# obstacles at the estimate, spread the particles round it (0.5 m, 20 deg) and let the scans pick.
# bench/amcl's garden lanes on demo session 10 run 1's SLAM map, the cloud thrown 0.8 m / 25 deg
# off twice: without it amcl never came back (mean error after 7.35 m); with it, back under 0.3 m
# after 31 and 13 scans (mean error after the throws 0.21 m), and no spread while localized.
lost_fit: 0.5
lost_scans: 3
lost_spread_xy: 0.5
lost_spread_a: 0.35
