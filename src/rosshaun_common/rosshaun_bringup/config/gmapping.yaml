# slam_gmapping for the 3sd scanner (5.5 m Sharp range, one sweep every ~2 s): the values
# rosshaun_navigation's bench/slam measured on garden_default and house_ground_floor. Every
# parameter's default and meaning: rosshaun_navigation README, slam_gmapping table.
particles: 30
maxUrange: 5.0
linearUpdate: 0.2
angularUpdate: 0.2
temporalUpdate: -1.0
llsamplerange: 0.02
llsamplestep: 0.02
lasamplerange: 0.01
lasamplestep: 0.01
