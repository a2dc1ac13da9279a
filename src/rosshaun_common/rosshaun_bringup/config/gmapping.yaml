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
# freeMargin 0.1: a beam that hits marks free space only up to 0.1 m before its endpoint, so the
# smeared endpoints round a thin trunk are not cleared by the neighbouring beams that pass it.
# bench/slam's garden (seeds 0-2, occMinimumHits 2): trunk outline cells mapped about half again
# as often (0.31 -> 0.46 with occMinimumHits 1), precision 0.407 -> 0.400. A trunk missing from
# the map let a lane run into the cherry tree and amcl lose the robot (session 7's demo run 3).
freeMargin: 0.1
