# A small fenced lawn (24 m^2) with one tree, for fast tests.
name: small_lawn
description: 6 x 4 m fenced lawn with one tree
environment: {outdoor: true, sun: 0.3, humidity: 0.2, wetness: 0.0}
start_pose: {x: 1.0, y: 1.0, yaw: 0.0}
dock_pose: {x: 0.5, y: 2.0, yaw: 3.14159}
datum: {latitude: 48.137, longitude: 11.575}
lawns:
  - name: lawn
    polygon: [[0, 0], [6, 0], [6, 4], [0, 4]]
obstacles:
  - name: fence
    type: fence
    closed: true
    points: [[-0.3, -0.3], [6.3, -0.3], [6.3, 4.3], [-0.3, 4.3]]
  - {name: tree, type: tree, circle: {center: [4.5, 2.0], radius: 0.12}}
