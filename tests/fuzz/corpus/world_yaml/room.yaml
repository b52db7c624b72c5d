# A hand-built test room: 4 x 3 m inside, one table with an open space under it, one closed
# cabinet (never seen inside) and nothing beyond the walls. Numbers are chosen so that
# the expected map can be worked out by hand (see tests/test_map_builder.cpp).
vantage_world: 1
name: test_room
templates:
  table_100x60:
    class: table
    parts:
      - {name: top, box: {size: [1.0, 0.6, 0.05]}, pose: [0, 0, 0.725, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.7]}, pose: [0.45, 0.25, 0.35, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.7]}, pose: [-0.45, 0.25, 0.35, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.7]}, pose: [0.45, -0.25, 0.35, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.7]}, pose: [-0.45, -0.25, 0.35, 0, 0, 0]}
objects:
  - {name: floor, class: floor, box: {size: [4.4, 3.4, 0.1]}, pose: [2.0, 1.5, -0.05, 0, 0, 0]}
  - {name: south, class: wall, wall: {from: [0, 0], to: [4, 0], thickness: 0.1, height: 2.0}}
  - {name: east, class: wall, wall: {from: [4, 0], to: [4, 3], thickness: 0.1, height: 2.0}}
  - {name: north, class: wall, wall: {from: [0, 3], to: [4, 3], thickness: 0.1, height: 2.0}}
  - {name: west, class: wall, wall: {from: [0, 0], to: [0, 3], thickness: 0.1, height: 2.0}}
  - {name: table, template: table_100x60, pose: [1.0, 2.0, 0, 0, 0, 0]}
  - {name: cabinet, class: cabinet, box: {size: [0.6, 0.4, 1.0]}, pose: [3.0, 0.5, 0.5, 0, 0, 0]}
start_poses:
  A: [2.5, 1.5, 0.0]
