# slam_gmapping for the 3sd scanner (5.5 m Sharp range, one sweep every ~2 s) on a lawn: the values
# rosshaun_navigation's bench/slam uses for garden_default. maxUrange 2.5 m: in sunlight the Sharp's
# range noise reaches 6-10 cm there, so farther readings only mark free space (indoors bench/slam
# uses 4.0). Every parameter's default and meaning: rosshaun_navigation README, slam_gmapping table.
particles: 30
maxUrange: 2.5
linearUpdate: 0.2
angularUpdate: 0.2
temporalUpdate: -1.0
llsamplerange: 0.02
llsamplestep: 0.02
lasamplerange: 0.01
lasamplestep: 0.01
