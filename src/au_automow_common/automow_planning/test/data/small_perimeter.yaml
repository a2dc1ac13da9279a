# A 6 x 4 m lawn recorded clockwise, with a flower bed that splits the lanes.
frame_id: map
lawns:
  - [[0.0, 0.0], [0.0, 4.0], [6.0, 4.0], [6.0, 0.0]]
no_go:
  - [[2.5, 1.5], [3.5, 1.5], [3.5, 2.5], [2.5, 2.5]]
