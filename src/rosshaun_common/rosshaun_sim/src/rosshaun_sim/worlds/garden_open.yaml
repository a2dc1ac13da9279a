# A large open lawn (600 m^2) with few landmarks within 5 m: the case where the thesis's mapping
# failed. Low border stones edge the lawn (invisible to the scanner); one tree stands in the
# middle; a hedge runs 8 m south of the lawn.
name: garden_open
description: open 30 x 20 m lawn, one tree, border stones, a far hedge
environment: {outdoor: true, sun: 0.8, humidity: 0.3, wetness: 0.0}
start_pose: {x: 2.0, y: 2.0, yaw: 0.0}
datum: {latitude: 48.137, longitude: 11.575}
lawns:
  - name: lawn
    polygon: [[0, 0], [30, 0], [30, 20], [0, 20]]
obstacles:
  - name: lawn_border
    type: border_stone
    height: 0.1
    closed: true
    points: [[-0.1, -0.1], [30.1, -0.1], [30.1, 20.1], [-0.1, 20.1]]
  - {name: oak, type: tree, circle: {center: [15.0, 10.0], radius: 0.25}}
  - name: far_hedge
    type: hedge
    polygon: [[-5, -8.8], [35, -8.8], [35, -8.0], [-5, -8.0]]
