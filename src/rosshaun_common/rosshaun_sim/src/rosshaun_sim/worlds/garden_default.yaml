# The default garden: an L-shaped lawn of 140 m^2 (perimeter 54 m) west of a house wall with a
# glass patio door, a fence to the south, a hedge to the east, a shed in the inner corner, two
# trees, a flower-bed island edged with low border stones (below the scan plane, above the
# bumper), a pond, and a narrow passage (1.0 m) between a shrub and the shed.
name: garden_default
description: L-shaped lawn with house wall, fence, hedge, shed, two trees, flower bed, pond
environment: {outdoor: true, sun: 0.5, humidity: 0.3, wetness: 0.0}
start_pose: {x: 1.0, y: 1.0, yaw: 0.0}
dock_pose: {x: 0.45, y: 2.0, yaw: 3.14159}
datum: {latitude: 48.137, longitude: 11.575}
lawns:
  - name: lawn
    polygon: [[0, 0], [15, 0], [15, 7], [7, 7], [7, 12], [0, 12]]
no_go:
  - name: flower_bed
    kind: flower_bed
    polygon: [[9, 3.8], [12, 3.8], [12, 5.4], [9, 5.4]]
  - name: pond
    kind: pond
    polygon: [[1.6, 9.4], [3.4, 9.4], [3.6, 10.2], [3.0, 10.8], [1.8, 10.6]]
obstacles:
  - {name: house_wall_south, type: wall, height: 3.0, points: [[-0.4, -0.6], [-0.4, 4.0]]}
  - {name: patio_door, type: glass, points: [[-0.4, 4.0], [-0.4, 6.0]]}
  - {name: house_wall_north, type: wall, height: 3.0, points: [[-0.4, 6.0], [-0.4, 12.8]]}
  - {name: fence_south, type: fence, points: [[-0.4, -0.6], [15.5, -0.6]]}
  - name: hedge_east
    type: hedge
    polygon: [[15.5, -0.6], [16.3, -0.6], [16.3, 7.6], [15.5, 7.6]]
  - {name: fence_neighbour, type: fence, points: [[10.0, 7.5], [15.5, 7.5]]}
  - name: shed
    type: wall
    height: 2.2
    surface: wood
    polygon: [[7.3, 7.3], [10.0, 7.3], [10.0, 10.5], [7.3, 10.5]]
  - {name: fence_east, type: fence, points: [[7.3, 10.5], [7.3, 12.8]]}
  - {name: fence_north, type: fence, points: [[-0.4, 12.8], [7.3, 12.8]]}
  - {name: apple_tree, type: tree, circle: {center: [3.5, 4.0], radius: 0.15}}
  - {name: cherry_tree, type: tree, circle: {center: [11.5, 2.2], radius: 0.12}}
  - {name: shrub, type: shrub, circle: {center: [5.8, 9.5], radius: 0.5}}
  - name: bed_border
    type: border_stone
    height: 0.1
    closed: true
    points: [[8.95, 3.75], [12.05, 3.75], [12.05, 5.45], [8.95, 5.45]]
