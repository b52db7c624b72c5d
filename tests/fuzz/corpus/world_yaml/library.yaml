vantage_world: 1
name: library
description: >-
  Simulated 25 x 15 m library. The stack hall (17 x 15 m) has two blocks of six double-sided
  1.8 m shelf rows (5 m long, 1.6 m aisles) with three reading tables (0.76 m) in the 5 m wide
  gap between the blocks; a study room (8 x 15 m), reached through two 1.05 m doorways in line
  with stack aisles, has two more reading tables, a circulation counter (1.00 m) and wall shelves.

templates:
  stack_500x60x180:             # double-sided shelf row along x
    class: shelf
    parts:
      - {box: {size: [4.96, 0.02, 1.80]}, pose: [0, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.60, 1.80]}, pose: [2.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.60, 1.80]}, pose: [-2.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [4.96, 0.60, 0.02]}, pose: [0, 0, 0.05, 0, 0, 0]}
      - {box: {size: [4.96, 0.60, 0.02]}, pose: [0, 0, 0.50, 0, 0, 0]}
      - {box: {size: [4.96, 0.60, 0.02]}, pose: [0, 0, 0.95, 0, 0, 0]}
      - {box: {size: [4.96, 0.60, 0.02]}, pose: [0, 0, 1.40, 0, 0, 0]}
      - {box: {size: [4.96, 0.60, 0.02]}, pose: [0, 0, 1.79, 0, 0, 0]}
  wall_shelf_100x40x180:        # single-sided shelf, opening faces +y
    class: shelf
    parts:
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [-0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.02, 1.80]}, pose: [0, -0.19, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.05, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.60, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.20, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.79, 0, 0, 0]}
  reading_table_240x120:        # top faces at 0.76 m, open underneath
    class: table
    parts:
      - {box: {size: [2.40, 1.20, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [1.10, 0.50, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-1.10, 0.50, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [1.10, -0.50, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-1.10, -0.50, 0.36, 0, 0, 0]}
  reading_table_200x100:
    class: table
    parts:
      - {box: {size: [2.00, 1.00, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [0.92, 0.42, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-0.92, 0.42, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [0.92, -0.42, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-0.92, -0.42, 0.36, 0, 0, 0]}
  reading_table_160x90:
    class: table
    parts:
      - {box: {size: [1.60, 0.90, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.73, 0.38, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.73, 0.38, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.73, -0.38, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.73, -0.38, 0.36, 0, 0, 0]}
  reading_table_140x80:
    class: table
    parts:
      - {box: {size: [1.40, 0.80, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.64, 0.34, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.64, 0.34, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.64, -0.34, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.64, -0.34, 0.36, 0, 0, 0]}
  round_table_d120:
    class: table
    parts:
      - {cylinder: {radius: 0.60, length: 0.04}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {cylinder: {radius: 0.05, length: 0.70}, pose: [0, 0, 0.37, 0, 0, 0]}
      - {cylinder: {radius: 0.30, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
  circulation_counter_240x70:   # top face at 1.00 m, solid base
    class: counter
    parts:
      - {box: {size: [2.40, 0.70, 0.04]}, pose: [0, 0, 0.98, 0, 0, 0]}
      - {box: {size: [2.40, 0.60, 0.96]}, pose: [0, 0.05, 0.48, 0, 0, 0]}
  chair:                        # faces +x (back on -x)
    class: chair
    parts:
      - {box: {size: [0.44, 0.44, 0.04]}, pose: [0, 0, 0.44, 0, 0, 0]}
      - {box: {size: [0.04, 0.44, 0.44]}, pose: [-0.20, 0, 0.68, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, -0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, -0.19, 0.21, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [25, 15, 0.05]}, pose: [12.5, 7.5, -0.025, 0, 0, 0]}
  - {class: wall, wall: {from: [0, 0], to: [25, 0], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [25, 0], to: [25, 15], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [25, 15], to: [0, 15], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [0, 15], to: [0, 0], thickness: 0.15, height: 3.0}}
  # stack hall | study room (x = 17), doorways y 2.575-3.625 and 11.375-12.425
  - {class: wall, wall: {from: [17, 0], to: [17, 2.5], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [17, 3.7], to: [17, 11.3], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [17, 12.5], to: [17, 15], thickness: 0.15, height: 3.0}}

  # stack hall: west block (x 1-6) and east block (x 11-16)
  - {name: stack_w1, template: stack_500x60x180, pose: [3.5, 2.0, 0, 0, 0, 0]}
  - {name: stack_w2, template: stack_500x60x180, pose: [3.5, 4.2, 0, 0, 0, 0]}
  - {name: stack_w3, template: stack_500x60x180, pose: [3.5, 6.4, 0, 0, 0, 0]}
  - {name: stack_w4, template: stack_500x60x180, pose: [3.5, 8.6, 0, 0, 0, 0]}
  - {name: stack_w5, template: stack_500x60x180, pose: [3.5, 10.8, 0, 0, 0, 0]}
  - {name: stack_w6, template: stack_500x60x180, pose: [3.5, 13.0, 0, 0, 0, 0]}
  - {name: stack_e1, template: stack_500x60x180, pose: [13.5, 2.0, 0, 0, 0, 0]}
  - {name: stack_e2, template: stack_500x60x180, pose: [13.5, 4.2, 0, 0, 0, 0]}
  - {name: stack_e3, template: stack_500x60x180, pose: [13.5, 6.4, 0, 0, 0, 0]}
  - {name: stack_e4, template: stack_500x60x180, pose: [13.5, 8.6, 0, 0, 0, 0]}
  - {name: stack_e5, template: stack_500x60x180, pose: [13.5, 10.8, 0, 0, 0, 0]}
  - {name: stack_e6, template: stack_500x60x180, pose: [13.5, 13.0, 0, 0, 0, 0]}
  # reading tables between the blocks
  - {name: table_1, template: reading_table_240x120, pose: [8.5, 11.0, 0, 0, 0, 1.5708]}
  - {name: chair_1, template: chair, pose: [7.65, 10.3, 0, 0, 0, 0]}
  - {name: chair_2, template: chair, pose: [7.65, 11.0, 0, 0, 0, 0]}
  - {name: chair_3, template: chair, pose: [7.65, 11.7, 0, 0, 0, 0]}
  - {name: chair_4, template: chair, pose: [9.35, 10.3, 0, 0, 0, 3.1416]}
  - {name: chair_5, template: chair, pose: [9.35, 11.0, 0, 0, 0, 3.1416]}
  - {name: chair_6, template: chair, pose: [9.35, 11.7, 0, 0, 0, 3.1416]}
  - {name: table_2, template: reading_table_160x90, pose: [8.5, 6.8, 0, 0, 0, 1.5708]}
  - {name: chair_7, template: chair, pose: [7.8, 6.4, 0, 0, 0, 0]}
  - {name: chair_8, template: chair, pose: [7.8, 7.2, 0, 0, 0, 0]}
  - {name: chair_9, template: chair, pose: [9.2, 6.4, 0, 0, 0, 3.1416]}
  - {name: chair_10, template: chair, pose: [9.2, 7.2, 0, 0, 0, 3.1416]}
  - {name: table_3, template: round_table_d120, pose: [8.5, 3.0, 0, 0, 0, 0]}
  - {name: chair_11, template: chair, pose: [7.65, 3.0, 0, 0, 0, 0]}
  - {name: chair_12, template: chair, pose: [9.35, 3.0, 0, 0, 0, 3.1416]}
  - {name: chair_13, template: chair, pose: [8.5, 2.15, 0, 0, 0, 1.5708]}
  - {name: chair_14, template: chair, pose: [8.5, 3.85, 0, 0, 0, -1.5708]}

  # study room
  - {name: table_4, template: reading_table_200x100, pose: [21.0, 10.5, 0, 0, 0, 0]}
  - {name: chair_15, template: chair, pose: [20.4, 9.75, 0, 0, 0, 1.5708]}
  - {name: chair_16, template: chair, pose: [21.0, 9.75, 0, 0, 0, 1.5708]}
  - {name: chair_17, template: chair, pose: [21.6, 9.75, 0, 0, 0, 1.5708]}
  - {name: chair_18, template: chair, pose: [20.4, 11.25, 0, 0, 0, -1.5708]}
  - {name: chair_19, template: chair, pose: [21.0, 11.25, 0, 0, 0, -1.5708]}
  - {name: chair_20, template: chair, pose: [21.6, 11.25, 0, 0, 0, -1.5708]}
  - {name: table_5, template: reading_table_140x80, pose: [21.0, 6.5, 0, 0, 0, 0]}
  - {name: chair_21, template: chair, pose: [20.65, 5.85, 0, 0, 0, 1.5708]}
  - {name: chair_22, template: chair, pose: [21.35, 5.85, 0, 0, 0, 1.5708]}
  - {name: chair_23, template: chair, pose: [20.65, 7.15, 0, 0, 0, -1.5708]}
  - {name: chair_24, template: chair, pose: [21.35, 7.15, 0, 0, 0, -1.5708]}
  - {name: circulation_counter, template: circulation_counter_240x70, pose: [21.5, 2.0, 0, 0, 0, 0]}
  - {name: chair_25, template: chair, pose: [21.5, 1.35, 0, 0, 0, 1.5708]}
  - {name: shelf_1, template: wall_shelf_100x40x180, pose: [24.7, 5.0, 0, 0, 0, 1.5708]}
  - {name: shelf_2, template: wall_shelf_100x40x180, pose: [24.7, 6.05, 0, 0, 0, 1.5708]}
  - {name: shelf_3, template: wall_shelf_100x40x180, pose: [24.7, 7.1, 0, 0, 0, 1.5708]}
  - {name: shelf_4, template: wall_shelf_100x40x180, pose: [24.7, 8.15, 0, 0, 0, 1.5708]}

start_poses:
  A: [0.9, 0.9, 0.0]          # stack hall, south-west corner
  B: [8.5, 14.0, -1.5708]     # stack hall, north end of the central reading area
  C: [24.0, 14.0, 3.1416]     # study room, north-east corner
