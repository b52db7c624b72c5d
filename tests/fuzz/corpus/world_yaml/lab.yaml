vantage_world: 1
name: lab
description: >-
  A 15 x 10 m robotics lab. The main lab (11 x 10 m) has three lab benches (0.90 m; two 3.6 m, one 2.4 m) with
  stools, tall shelves along the west and north walls, tool cabinets and a free-standing 1.6 m
  screen; a partition wall with a 1.1 m doorway separates an office corner (4 x 10 m) with a desk.

templates:
  bench_360x80:                 # lab bench, top face at 0.90 m, open underneath
    class: table
    parts:
      - {box: {size: [3.60, 0.80, 0.04]}, pose: [0, 0, 0.88, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [1.74, 0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [-1.74, 0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [1.74, -0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [-1.74, -0.34, 0.43, 0, 0, 0]}
  bench_240x80:                 # shorter lab bench, top face at 0.90 m
    class: table
    parts:
      - {box: {size: [2.40, 0.80, 0.04]}, pose: [0, 0, 0.88, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [1.14, 0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [-1.14, 0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [1.14, -0.34, 0.43, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.86]}, pose: [-1.14, -0.34, 0.43, 0, 0, 0]}
  desk_140x70:                  # top face at 0.74 m
    class: desk
    parts:
      - {box: {size: [1.40, 0.70, 0.03]}, pose: [0, 0, 0.725, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [0.65, 0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [-0.65, 0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [0.65, -0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [-0.65, -0.30, 0.355, 0, 0, 0]}
  stool:                        # round lab stool, seat 0.67 m
    class: chair
    parts:
      - {cylinder: {radius: 0.22, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
      - {cylinder: {radius: 0.025, length: 0.61}, pose: [0, 0, 0.325, 0, 0, 0]}
      - {cylinder: {radius: 0.18, length: 0.04}, pose: [0, 0, 0.65, 0, 0, 0]}
  chair:                        # faces +x (back on -x)
    class: chair
    parts:
      - {box: {size: [0.44, 0.44, 0.04]}, pose: [0, 0, 0.44, 0, 0, 0]}
      - {box: {size: [0.04, 0.44, 0.44]}, pose: [-0.20, 0, 0.68, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, -0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, -0.19, 0.21, 0, 0, 0]}
  tall_shelf_100x45x200:        # open shelf, opening faces +y
    class: shelf
    parts:
      - {box: {size: [0.02, 0.45, 2.00]}, pose: [0.49, 0, 1.00, 0, 0, 0]}
      - {box: {size: [0.02, 0.45, 2.00]}, pose: [-0.49, 0, 1.00, 0, 0, 0]}
      - {box: {size: [0.96, 0.02, 2.00]}, pose: [0, -0.215, 1.00, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 0.05, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 0.45, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 0.85, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 1.25, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 1.65, 0, 0, 0]}
      - {box: {size: [0.96, 0.43, 0.02]}, pose: [0, 0.01, 1.99, 0, 0, 0]}
  tool_cabinet_90x50x110:
    class: cabinet
    parts:
      - {box: {size: [0.90, 0.50, 1.10]}, pose: [0, 0, 0.55, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [15, 10, 0.05]}, pose: [7.5, 5, -0.025, 0, 0, 0]}
  - {class: wall, wall: {from: [0, 0], to: [15, 0], thickness: 0.15, height: 2.8}}
  - {class: wall, wall: {from: [15, 0], to: [15, 10], thickness: 0.15, height: 2.8}}
  - {class: wall, wall: {from: [15, 10], to: [0, 10], thickness: 0.15, height: 2.8}}
  - {class: wall, wall: {from: [0, 10], to: [0, 0], thickness: 0.15, height: 2.8}}
  # partition wall at x = 11, doorway y 4.45-5.55
  - {name: partition_s, class: wall, wall: {from: [11, 0], to: [11, 4.4], thickness: 0.1, height: 2.8}}
  - {name: partition_n, class: wall, wall: {from: [11, 5.6], to: [11, 10], thickness: 0.1, height: 2.8}}
  # free-standing screen, 1.6 m high
  - {name: screen, class: wall, wall: {from: [8.5, 6.5], to: [8.5, 9.0], thickness: 0.1, height: 1.6}}

  # main lab: three benches with stools on their south side
  - {name: bench_1, template: bench_360x80, pose: [5.5, 2.8, 0, 0, 0, 0]}
  - {name: bench_2, template: bench_360x80, pose: [5.5, 5.2, 0, 0, 0, 0]}
  - {name: bench_3, template: bench_240x80, pose: [4.9, 7.6, 0, 0, 0, 0]}
  - {name: stool_1, template: stool, pose: [4.8, 2.1, 0, 0, 0, 0]}
  - {name: stool_2, template: stool, pose: [6.2, 2.1, 0, 0, 0, 0]}
  - {name: stool_3, template: stool, pose: [4.8, 4.5, 0, 0, 0, 0]}
  - {name: stool_4, template: stool, pose: [6.2, 4.5, 0, 0, 0, 0]}
  - {name: stool_5, template: stool, pose: [4.3, 6.9, 0, 0, 0, 0]}
  - {name: stool_6, template: stool, pose: [5.5, 6.9, 0, 0, 0, 0]}
  # tall shelves: north wall (opening south), west wall (opening east)
  - {name: shelf_n1, template: tall_shelf_100x45x200, pose: [1.5, 9.65, 0, 0, 0, 3.1416]}
  - {name: shelf_n2, template: tall_shelf_100x45x200, pose: [2.55, 9.65, 0, 0, 0, 3.1416]}
  - {name: shelf_n3, template: tall_shelf_100x45x200, pose: [3.6, 9.65, 0, 0, 0, 3.1416]}
  - {name: shelf_n4, template: tall_shelf_100x45x200, pose: [4.65, 9.65, 0, 0, 0, 3.1416]}
  - {name: shelf_w1, template: tall_shelf_100x45x200, pose: [0.35, 3.5, 0, 0, 0, -1.5708]}
  - {name: shelf_w2, template: tall_shelf_100x45x200, pose: [0.35, 4.55, 0, 0, 0, -1.5708]}
  - {name: shelf_w3, template: tall_shelf_100x45x200, pose: [0.35, 5.6, 0, 0, 0, -1.5708]}
  - {name: cabinet_1, template: tool_cabinet_90x50x110, pose: [9.0, 0.35, 0, 0, 0, 0]}
  - {name: cabinet_2, template: tool_cabinet_90x50x110, pose: [10.0, 0.35, 0, 0, 0, 0]}

  # office corner behind the partition
  - {name: desk_1, template: desk_140x70, pose: [14.45, 7.5, 0, 0, 0, 1.5708]}
  - {name: chair_1, template: chair, pose: [13.85, 7.5, 0, 0, 0, 0]}
  - {name: shelf_e1, template: tall_shelf_100x45x200, pose: [11.3, 8.0, 0, 0, 0, -1.5708]}
  - {name: cabinet_3, template: tool_cabinet_90x50x110, pose: [14.6, 3.5, 0, 0, 0, 1.5708]}

start_poses:
  A: [1.0, 1.0, 0.0]          # main lab, south-west corner
  B: [9.8, 9.2, -1.5708]      # main lab, north-east corner behind the screen
  C: [13.0, 1.0, 1.5708]      # office corner, south end
