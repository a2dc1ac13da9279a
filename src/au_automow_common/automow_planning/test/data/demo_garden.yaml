image: demo_garden.pgm
resolution: 0.05000000074505806
origin: [-4.800000000000001, -5.2, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
