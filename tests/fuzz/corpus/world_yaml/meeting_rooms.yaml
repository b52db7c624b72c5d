vantage_world: 1
name: meeting_rooms
description: >-
  A 10 x 6 m meeting suite: a 1.7 m corridor along the south side and two meeting rooms off it,
  a conference room (5.9 x 4.1 m) with a 3.0 x 1.2 m conference table (0.75 m) and eight chairs,
  and a huddle room (3.9 x 4.1 m) with a round high table (1.05 m) and four bar stools.

templates:
  conference_table_300x120:     # top face at 0.75 m, open underneath
    class: table
    parts:
      - {box: {size: [3.00, 1.20, 0.04]}, pose: [0, 0, 0.73, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.71]}, pose: [1.40, 0.50, 0.355, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.71]}, pose: [-1.40, 0.50, 0.355, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.71]}, pose: [1.40, -0.50, 0.355, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.71]}, pose: [-1.40, -0.50, 0.355, 0, 0, 0]}
  high_table_round_d80:         # round top face at 1.05 m on a pedestal
    class: table
    parts:
      - {cylinder: {radius: 0.40, length: 0.04}, pose: [0, 0, 1.03, 0, 0, 0]}
      - {cylinder: {radius: 0.04, length: 0.99}, pose: [0, 0, 0.515, 0, 0, 0]}
      - {cylinder: {radius: 0.25, length: 0.02}, pose: [0, 0, 0.01, 0, 0, 0]}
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
  shelf_100x40x180:             # open shelf, opening faces +y
    class: shelf
    parts:
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [-0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.02, 1.80]}, pose: [0, -0.19, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.05, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.60, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.20, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.79, 0, 0, 0]}
  cabinet_120x45x90:
    class: cabinet
    parts:
      - {box: {size: [1.20, 0.45, 0.90]}, pose: [0, 0, 0.45, 0, 0, 0]}
  credenza_160x45x90:
    class: cabinet
    parts:
      - {box: {size: [1.60, 0.45, 0.90]}, pose: [0, 0, 0.45, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [10, 6, 0.05]}, pose: [5, 3, -0.025, 0, 0, 0]}
  - {class: wall, wall: {from: [0, 0], to: [10, 0], thickness: 0.15, height: 2.7}}
  - {class: wall, wall: {from: [10, 0], to: [10, 6], thickness: 0.15, height: 2.7}}
  - {class: wall, wall: {from: [10, 6], to: [0, 6], thickness: 0.15, height: 2.7}}
  - {class: wall, wall: {from: [0, 6], to: [0, 0], thickness: 0.15, height: 2.7}}
  # corridor wall (y = 1.8), doorways x 4.45-5.55 (conference) and 6.65-7.75 (huddle room)
  - {class: wall, wall: {from: [0, 1.8], to: [4.4, 1.8], thickness: 0.1, height: 2.7}}
  - {class: wall, wall: {from: [5.6, 1.8], to: [6.6, 1.8], thickness: 0.1, height: 2.7}}
  - {class: wall, wall: {from: [7.8, 1.8], to: [10, 1.8], thickness: 0.1, height: 2.7}}
  - {class: wall, wall: {from: [6, 1.8], to: [6, 6], thickness: 0.1, height: 2.7}}

  # conference room
  - {name: conference_table, template: conference_table_300x120, pose: [3.0, 3.7, 0, 0, 0, 0]}
  - {name: chair_1, template: chair, pose: [2.0, 2.85, 0, 0, 0, 1.5708]}
  - {name: chair_2, template: chair, pose: [3.0, 2.85, 0, 0, 0, 1.5708]}
  - {name: chair_3, template: chair, pose: [4.0, 2.85, 0, 0, 0, 1.5708]}
  - {name: chair_4, template: chair, pose: [2.0, 4.55, 0, 0, 0, -1.5708]}
  - {name: chair_5, template: chair, pose: [3.0, 4.55, 0, 0, 0, -1.5708]}
  - {name: chair_6, template: chair, pose: [4.0, 4.55, 0, 0, 0, -1.5708]}
  - {name: chair_7, template: chair, pose: [1.25, 3.7, 0, 0, 0, 0]}
  - {name: chair_8, template: chair, pose: [4.75, 3.7, 0, 0, 0, 3.1416]}
  - {name: credenza, template: credenza_160x45x90, pose: [3.0, 5.65, 0, 0, 0, 0]}

  # huddle room
  - {name: high_table, template: high_table_round_d80, pose: [8.0, 4.0, 0, 0, 0, 0]}
  - {name: stool_1, template: bar_stool, pose: [7.3, 4.0, 0, 0, 0, 0]}
  - {name: stool_2, template: bar_stool, pose: [8.7, 4.0, 0, 0, 0, 0]}
  - {name: stool_3, template: bar_stool, pose: [8.0, 3.3, 0, 0, 0, 0]}
  - {name: stool_4, template: bar_stool, pose: [8.0, 4.7, 0, 0, 0, 0]}
  - {name: shelf_1, template: shelf_100x40x180, pose: [9.65, 4.5, 0, 0, 0, 1.5708]}
  - {name: cabinet_1, template: cabinet_120x45x90, pose: [7.0, 5.65, 0, 0, 0, 0]}

  # corridor
  - {name: cabinet_2, template: cabinet_120x45x90, pose: [3.0, 0.35, 0, 0, 0, 0]}

start_poses:
  A: [0.9, 0.9, 0.0]          # corridor, west end
  B: [0.8, 5.2, -1.5708]      # conference room, north-west corner
  C: [9.2, 2.5, 1.5708]       # huddle room, south-east corner
