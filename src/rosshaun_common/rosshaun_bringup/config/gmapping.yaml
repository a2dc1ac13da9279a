# slam_gmapping for the 3sd scanner (5.5 m Sharp range, one sweep every ~2 s) on a lawn: what
# rosshaun_navigation's bench/slam measured in garden_default (see its README). Motion noise from
# the simulated robot's own odometry error (about 1.1 % of the distance, 0.0023 rad/m, 3.5 % of
# turn angles) with a margin of 2-3; ogain 8 because a scan on the lawn sees one fence or hedge
# at 1-2 m, its beams far from independent. The scan matcher's obstacles (matchThreshold,
# matchMinimumHits) keep their defaults. Every parameter's default and meaning:
# rosshaun_navigation README, slam_gmapping table.
particles: 30
maxUrange: 5.0
linearUpdate: 0.2
angularUpdate: 0.2
temporalUpdate: -1.0
srr: 0.02
srt: 0.03
str: 0.004
stt: 0.06
ogain: 8.0
# occMinimumHits 2: a cell is published occupied only after two hits, so single stray echoes
# (grass, a droplet) and single misplaced endpoints stay out of the map amcl later matches against.
occMinimumHits: 2
