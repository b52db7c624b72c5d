vantage_world: 1
name: office
description: >-
  Default world: a 12 x 8 m office. A 2 m corridor along the south side, an open-plan area
  (7.4 x 5.9 m) with four desks in two back-to-back pairs and three shelves, and a meeting room
  (4.4 x 5.9 m) with a meeting table for eight and a cabinet. Doorways are 1.1 m clear.

templates:
  desk_140x70:                  # top face at 0.74 m, open underneath
    class: desk
    parts:
      - {box: {size: [1.40, 0.70, 0.03]}, pose: [0, 0, 0.725, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [0.65, 0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [-0.65, 0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [0.65, -0.30, 0.355, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.71]}, pose: [-0.65, -0.30, 0.355, 0, 0, 0]}
  meeting_table_240x110:        # top face at 0.76 m
    class: table
    parts:
      - {box: {size: [2.40, 1.10, 0.04]}, pose: [0, 0, 0.74, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [1.10, 0.45, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-1.10, 0.45, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [1.10, -0.45, 0.36, 0, 0, 0]}
      - {box: {size: [0.06, 0.06, 0.72]}, pose: [-1.10, -0.45, 0.36, 0, 0, 0]}
  chair:                        # faces +x (back on -x), seat 0.46 m, back 0.90 m
    class: chair
    parts:
      - {box: {size: [0.44, 0.44, 0.04]}, pose: [0, 0, 0.44, 0, 0, 0]}
      - {box: {size: [0.04, 0.44, 0.44]}, pose: [-0.20, 0, 0.68, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, -0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, -0.19, 0.21, 0, 0, 0]}
  shelf_100x40x180:             # open bookshelf, opening faces +y
    class: shelf
    parts:
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [-0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.02, 1.80]}, pose: [0, -0.19, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.05, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.50, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.95, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.40, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.79, 0, 0, 0]}
  cabinet_120x45x90:
    class: cabinet
    parts:
      - {box: {size: [1.20, 0.45, 0.90]}, pose: [0, 0, 0.45, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [12, 8, 0.05]}, pose: [6, 4, -0.025, 0, 0, 0]}
  # outer walls
  - {class: wall, wall: {from: [0, 0], to: [12, 0], thickness: 0.15, height: 2.6}}
  - {class: wall, wall: {from: [12, 0], to: [12, 8], thickness: 0.15, height: 2.6}}
  - {class: wall, wall: {from: [12, 8], to: [0, 8], thickness: 0.15, height: 2.6}}
  - {class: wall, wall: {from: [0, 8], to: [0, 0], thickness: 0.15, height: 2.6}}
  # corridor wall (y = 2) with doorways x 2.05-3.15 (open plan) and 9.05-10.15 (meeting room)
  - {class: wall, wall: {from: [0, 2], to: [2.0, 2], thickness: 0.1, height: 2.6}}
  - {class: wall, wall: {from: [3.2, 2], to: [9.0, 2], thickness: 0.1, height: 2.6}}
  - {class: wall, wall: {from: [10.2, 2], to: [12, 2], thickness: 0.1, height: 2.6}}
  # open plan | meeting room
  - {class: wall, wall: {from: [7.5, 2], to: [7.5, 8], thickness: 0.1, height: 2.6}}

  # open-plan area: two back-to-back desk pairs
  - {name: desk_1, template: desk_140x70, pose: [2.5, 5.3, 0, 0, 0, 0]}
  - {name: desk_2, template: desk_140x70, pose: [2.5, 6.05, 0, 0, 0, 3.1416]}
  - {name: desk_3, template: desk_140x70, pose: [5.0, 5.3, 0, 0, 0, 0]}
  - {name: desk_4, template: desk_140x70, pose: [5.0, 6.05, 0, 0, 0, 3.1416]}
  - {name: chair_1, template: chair, pose: [2.5, 4.7, 0, 0, 0, 1.5708]}
  - {name: chair_2, template: chair, pose: [2.5, 6.65, 0, 0, 0, -1.5708]}
  - {name: chair_3, template: chair, pose: [5.0, 4.7, 0, 0, 0, 1.5708]}
  - {name: chair_4, template: chair, pose: [5.0, 6.65, 0, 0, 0, -1.5708]}
  - {name: shelf_1, template: shelf_100x40x180, pose: [0.3, 3.0, 0, 0, 0, -1.5708]}
  - {name: shelf_2, template: shelf_100x40x180, pose: [0.3, 4.6, 0, 0, 0, -1.5708]}
  - {name: shelf_3, template: shelf_100x40x180, pose: [7.2, 3.0, 0, 0, 0, 1.5708]}

  # meeting room
  - {name: meeting_table, template: meeting_table_240x110, pose: [9.75, 5.0, 0, 0, 0, 1.5708]}
  - {name: chair_5, template: chair, pose: [8.95, 4.2, 0, 0, 0, 0]}
  - {name: chair_6, template: chair, pose: [8.95, 5.0, 0, 0, 0, 0]}
  - {name: chair_7, template: chair, pose: [8.95, 5.8, 0, 0, 0, 0]}
  - {name: chair_8, template: chair, pose: [10.55, 4.2, 0, 0, 0, 3.1416]}
  - {name: chair_9, template: chair, pose: [10.55, 5.0, 0, 0, 0, 3.1416]}
  - {name: chair_10, template: chair, pose: [10.55, 5.8, 0, 0, 0, 3.1416]}
  - {name: chair_11, template: chair, pose: [9.75, 3.55, 0, 0, 0, 1.5708]}
  - {name: chair_12, template: chair, pose: [9.75, 6.45, 0, 0, 0, -1.5708]}
  - {name: cabinet_1, template: cabinet_120x45x90, pose: [11.65, 3.2, 0, 0, 0, 1.5708]}

  # corridor
  - {name: cabinet_2, template: cabinet_120x45x90, pose: [6.0, 0.35, 0, 0, 0, 0]}

start_poses:
  A: [1.0, 1.0, 0.0]          # corridor, west end
  B: [1.0, 7.2, -1.5708]      # open-plan area, north-west corner
  C: [11.0, 7.2, 3.1416]      # meeting room, north-east corner
