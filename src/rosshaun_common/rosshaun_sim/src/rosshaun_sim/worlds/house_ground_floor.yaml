# The ground floor of a house, as in the thesis's indoor tests: a play room (south-west), a
# kitchen (north-west) and a living room (east), joined by 0.9 m doorways. Furniture: kitchen
# counter, a table of which only the legs reach the scan plane, a sofa, a toy box; a wardrobe
# mirror and a glass door to the garden, which the IR sensor does not see.
name: house_ground_floor
description: kitchen, play room and living room with furniture, a mirror and a glass door
environment: {outdoor: false, sun: 0.0, humidity: 0.4, wetness: 0.0}
start_pose: {x: 6.0, y: 3.0, yaw: 0.0}
lawns: []
obstacles:
  - {name: outer_west, type: wall, points: [[0, 0], [0, 8]]}
  - {name: outer_north, type: wall, points: [[0, 8], [10, 8]]}
  - {name: outer_east_north, type: wall, points: [[10, 8], [10, 3.6]]}
  - {name: wardrobe_mirror, type: mirror, points: [[9.95, 3.6], [9.95, 2.0]]}
  - {name: outer_east_south, type: wall, points: [[10, 3.6], [10, 0]]}
  - {name: outer_south_east, type: wall, points: [[10, 0], [8, 0]]}
  - {name: garden_door, type: glass, points: [[8, 0], [6, 0]]}
  - {name: outer_south_west, type: wall, points: [[6, 0], [0, 0]]}
  - {name: inner_x4_a, type: wall, points: [[4, 0], [4, 1.5]]}
  - {name: inner_x4_b, type: wall, points: [[4, 2.4], [4, 5.6]]}
  - {name: inner_x4_c, type: wall, points: [[4, 6.5], [4, 8]]}
  - {name: inner_y4_a, type: wall, points: [[0, 4], [1.5, 4]]}
  - {name: inner_y4_b, type: wall, points: [[2.4, 4], [4, 4]]}
  - {name: kitchen_counter, type: furniture, height: 0.9,
     polygon: [[0, 5.0], [0.6, 5.0], [0.6, 8.0], [0, 8.0]]}
  - {name: table_leg_1, type: furniture, height: 0.75, circle: {center: [2.05, 5.55], radius: 0.03}}
  - {name: table_leg_2, type: furniture, height: 0.75, circle: {center: [2.95, 5.55], radius: 0.03}}
  - {name: table_leg_3, type: furniture, height: 0.75, circle: {center: [2.05, 6.45], radius: 0.03}}
  - {name: table_leg_4, type: furniture, height: 0.75, circle: {center: [2.95, 6.45], radius: 0.03}}
  - {name: sofa, type: furniture, surface: fabric, polygon: [[5, 7.0], [7, 7.0], [7, 7.9], [5, 7.9]]}
  - {name: toy_box, type: furniture, height: 0.5, polygon: [[0.2, 0.2], [1.0, 0.2], [1.0, 0.8], [0.2, 0.8]]}
