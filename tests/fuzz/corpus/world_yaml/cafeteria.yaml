vantage_world: 1
name: cafeteria
description: >-
  Simulated 30 x 20 m cafeteria. The dining hall (30 x 14 m) has four pillars, six tables (two
  square and two round at 0.76 m, two high tables at 1.05 m) with chairs and bar stools, and a
  6 m serving counter (0.95 m); a kitchen and store (30 x 6 m) with racks, cabinets and a walk-in
  fridge lies behind a wall with two 1.25 m doorways.

templates:
  square_table_120:             # top faces at 0.76 m, open underneath
    class: table
    parts:
      - {box: {size: [1.20, 1.20, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.53, 0.53, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.53, 0.53, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.53, -0.53, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.53, -0.53, 0.36, 0, 0, 0]}
  square_table_90:
    class: table
    parts:
      - {box: {size: [0.90, 0.90, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.40, 0.40, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.40, 0.40, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [0.40, -0.40, 0.36, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.72]}, pose: [-0.40, -0.40, 0.36, 0, 0, 0]}
  round_table_d120:
    class: table
    parts:
      - {cylinder: {radius: 0.60, length: 0.04}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {cylinder: {radius: 0.05, length: 0.70}, pose: [0, 0, 0.37, 0, 0, 0]}
      - {cylinder: {radius: 0.30, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
  round_table_d90:
    class: table
    parts:
      - {cylinder: {radius: 0.45, length: 0.04}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {cylinder: {radius: 0.04, length: 0.70}, pose: [0, 0, 0.37, 0, 0, 0]}
      - {cylinder: {radius: 0.25, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
  high_table_round_d70:         # top face at 1.05 m
    class: table
    parts:
      - {cylinder: {radius: 0.35, length: 0.04}, pose: [0, 0, 1.03, 0, 0, 0]}
      - {cylinder: {radius: 0.04, length: 0.99}, pose: [0, 0, 0.515, 0, 0, 0]}
      - {cylinder: {radius: 0.25, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
  high_table_160x60:            # top face at 1.05 m
    class: table
    parts:
      - {box: {size: [1.60, 0.60, 0.04]}, pose: [0, 0, 1.03, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 1.01]}, pose: [0.74, 0.24, 0.505, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 1.01]}, pose: [-0.74, 0.24, 0.505, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 1.01]}, pose: [0.74, -0.24, 0.505, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 1.01]}, pose: [-0.74, -0.24, 0.505, 0, 0, 0]}
  serving_counter_600x80:       # top face at 0.95 m, solid base set back on the -y (customer) side
    class: counter
    parts:
      - {box: {size: [6.00, 0.80, 0.04]}, pose: [0, 0, 0.93, 0, 0, 0]}
      - {box: {size: [6.00, 0.70, 0.91]}, pose: [0, 0.05, 0.455, 0, 0, 0]}
  chair:                        # faces +x (back on -x)
    class: chair
    parts:
      - {box: {size: [0.44, 0.44, 0.04]}, pose: [0, 0, 0.44, 0, 0, 0]}
      - {box: {size: [0.04, 0.44, 0.44]}, pose: [-0.20, 0, 0.68, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, -0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, -0.19, 0.21, 0, 0, 0]}
  bar_stool:                    # seat 0.76 m
    class: chair
    parts:
      - {cylinder: {radius: 0.22, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
      - {cylinder: {radius: 0.025, length: 0.70}, pose: [0, 0, 0.37, 0, 0, 0]}
      - {cylinder: {radius: 0.18, length: 0.04}, pose: [0, 0, 0.74, 0, 0, 0]}
  pillar:
    class: wall
    parts:
      - {cylinder: {radius: 0.30, length: 3.0}, pose: [0, 0, 1.5, 0, 0, 0]}
  rack_120x50x180:              # open storage rack
    class: shelf
    parts:
      - {box: {size: [0.03, 0.03, 1.80]}, pose: [0.585, 0.235, 0.90, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 1.80]}, pose: [-0.585, 0.235, 0.90, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 1.80]}, pose: [0.585, -0.235, 0.90, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 1.80]}, pose: [-0.585, -0.235, 0.90, 0, 0, 0]}
      - {box: {size: [1.20, 0.50, 0.02]}, pose: [0, 0, 0.15, 0, 0, 0]}
      - {box: {size: [1.20, 0.50, 0.02]}, pose: [0, 0, 0.70, 0, 0, 0]}
      - {box: {size: [1.20, 0.50, 0.02]}, pose: [0, 0, 1.25, 0, 0, 0]}
      - {box: {size: [1.20, 0.50, 0.02]}, pose: [0, 0, 1.79, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [30, 20, 0.05]}, pose: [15, 10, -0.025, 0, 0, 0]}
  - {class: wall, wall: {from: [0, 0], to: [30, 0], thickness: 0.2, height: 3.0}}
  - {class: wall, wall: {from: [30, 0], to: [30, 20], thickness: 0.2, height: 3.0}}
  - {class: wall, wall: {from: [30, 20], to: [0, 20], thickness: 0.2, height: 3.0}}
  - {class: wall, wall: {from: [0, 20], to: [0, 0], thickness: 0.2, height: 3.0}}
  # hall | kitchen (y = 14), doorways x 8.075-9.325 and 20.675-21.925
  - {class: wall, wall: {from: [0, 14], to: [8.0, 14], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [9.4, 14], to: [20.6, 14], thickness: 0.15, height: 3.0}}
  - {class: wall, wall: {from: [22.0, 14], to: [30, 14], thickness: 0.15, height: 3.0}}
  - {name: pillar_1, template: pillar, pose: [10, 4, 0, 0, 0, 0]}
  - {name: pillar_2, template: pillar, pose: [20, 4, 0, 0, 0, 0]}
  - {name: pillar_3, template: pillar, pose: [10, 9.5, 0, 0, 0, 0]}
  - {name: pillar_4, template: pillar, pose: [20, 9.5, 0, 0, 0, 0]}

  # dining hall
  - {name: table_1, template: square_table_120, pose: [5, 4, 0, 0, 0, 0]}
  - {name: chair_1, template: chair, pose: [4.15, 4, 0, 0, 0, 0]}
  - {name: chair_2, template: chair, pose: [5.85, 4, 0, 0, 0, 3.1416]}
  - {name: chair_3, template: chair, pose: [5, 3.15, 0, 0, 0, 1.5708]}
  - {name: chair_4, template: chair, pose: [5, 4.85, 0, 0, 0, -1.5708]}
  - {name: table_2, template: square_table_90, pose: [5, 9.5, 0, 0, 0, 0]}
  - {name: chair_5, template: chair, pose: [4.3, 9.5, 0, 0, 0, 0]}
  - {name: chair_6, template: chair, pose: [5.7, 9.5, 0, 0, 0, 3.1416]}
  - {name: chair_7, template: chair, pose: [5, 8.8, 0, 0, 0, 1.5708]}
  - {name: chair_8, template: chair, pose: [5, 10.2, 0, 0, 0, -1.5708]}
  - {name: table_3, template: round_table_d120, pose: [15, 4, 0, 0, 0, 0]}
  - {name: chair_9, template: chair, pose: [14.15, 4, 0, 0, 0, 0]}
  - {name: chair_10, template: chair, pose: [15.85, 4, 0, 0, 0, 3.1416]}
  - {name: chair_11, template: chair, pose: [15, 3.15, 0, 0, 0, 1.5708]}
  - {name: chair_12, template: chair, pose: [15, 4.85, 0, 0, 0, -1.5708]}
  - {name: table_4, template: round_table_d90, pose: [15, 9, 0, 0, 0, 0]}
  - {name: chair_13, template: chair, pose: [14.3, 9, 0, 0, 0, 0]}
  - {name: chair_14, template: chair, pose: [15.7, 9, 0, 0, 0, 3.1416]}
  - {name: chair_15, template: chair, pose: [15, 8.3, 0, 0, 0, 1.5708]}
  - {name: chair_16, template: chair, pose: [15, 9.7, 0, 0, 0, -1.5708]}
  - {name: high_table_1, template: high_table_round_d70, pose: [25, 4, 0, 0, 0, 0]}
  - {name: stool_1, template: bar_stool, pose: [25.0, 4.6, 0, 0, 0, 0]}
  - {name: stool_2, template: bar_stool, pose: [24.5, 3.7, 0, 0, 0, 0]}
  - {name: stool_3, template: bar_stool, pose: [25.5, 3.7, 0, 0, 0, 0]}
  - {name: high_table_2, template: high_table_160x60, pose: [25, 9.5, 0, 0, 0, 0]}
  - {name: stool_4, template: bar_stool, pose: [24.6, 8.85, 0, 0, 0, 0]}
  - {name: stool_5, template: bar_stool, pose: [25.4, 8.85, 0, 0, 0, 0]}
  - {name: stool_6, template: bar_stool, pose: [24.6, 10.15, 0, 0, 0, 0]}
  - {name: stool_7, template: bar_stool, pose: [25.4, 10.15, 0, 0, 0, 0]}
  - {name: serving_counter, template: serving_counter_600x80, pose: [15, 12.6, 0, 0, 0, 0]}
  - {name: drinks_cooler, class: furniture, box: {size: [1.00, 0.70, 2.00]}, pose: [19.5, 13.45, 1.0, 0, 0, 0]}
  - {name: bin_1, class: clutter, cylinder: {radius: 0.25, length: 0.90}, pose: [0.6, 7.0, 0.45, 0, 0, 0]}
  - {name: bin_2, class: clutter, cylinder: {radius: 0.25, length: 0.90}, pose: [29.4, 7.0, 0.45, 0, 0, 0]}

  # kitchen and store
  - {name: rack_1, template: rack_120x50x180, pose: [2.0, 19.6, 0, 0, 0, 0]}
  - {name: rack_2, template: rack_120x50x180, pose: [3.3, 19.6, 0, 0, 0, 0]}
  - {name: rack_3, template: rack_120x50x180, pose: [4.6, 19.6, 0, 0, 0, 0]}
  - {name: cabinet_1, class: cabinet, box: {size: [3.00, 0.60, 0.90]}, pose: [13.5, 14.4, 0.45, 0, 0, 0]}
  - {name: range, class: furniture, box: {size: [1.60, 0.80, 0.90]}, pose: [15, 19.45, 0.45, 0, 0, 0]}
  - {name: walk_in_fridge, class: furniture, box: {size: [3.00, 2.50, 2.40]}, pose: [27.5, 18.5, 1.2, 0, 0, 0]}

start_poses:
  A: [1.5, 1.5, 0.0]          # dining hall, south-west corner
  B: [28.5, 1.5, 1.5708]      # dining hall, south-east corner
  C: [3.0, 17.0, 0.0]         # kitchen, west end
