vantage_world: 1
name: apartment
description: >-
  Simulated 14 x 10 m apartment: a living room (8 x 6 m) with a sofa, an armchair and a coffee
  table (0.45 m); a kitchen (6 x 6 m) with an L-shaped counter (0.90 m) and a kitchen table
  (0.78 m); a bedroom (7.5 x 4 m) with a bed, a nightstand (0.60 m) and a desk (0.74 m); a
  bathroom and an entrance hall. All doorways are 1.1 m clear, kitchen-living opening 1.3 m.

templates:
  sofa_200x90:                  # faces +y (back on -y)
    class: sofa
    parts:
      - {box: {size: [1.60, 0.70, 0.42]}, pose: [0, 0.10, 0.21, 0, 0, 0]}
      - {box: {size: [0.20, 0.70, 0.62]}, pose: [0.90, 0.10, 0.31, 0, 0, 0]}
      - {box: {size: [0.20, 0.70, 0.62]}, pose: [-0.90, 0.10, 0.31, 0, 0, 0]}
      - {box: {size: [2.00, 0.20, 0.82]}, pose: [0, -0.35, 0.41, 0, 0, 0]}
  coffee_table_100x55:          # top face at 0.45 m
    class: table
    parts:
      - {box: {size: [1.00, 0.55, 0.03]}, pose: [0, 0, 0.435, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.42]}, pose: [0.46, 0.235, 0.21, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.42]}, pose: [-0.46, 0.235, 0.21, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.42]}, pose: [0.46, -0.235, 0.21, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.42]}, pose: [-0.46, -0.235, 0.21, 0, 0, 0]}
  kitchen_table_120x80:         # top face at 0.78 m
    class: table
    parts:
      - {box: {size: [1.20, 0.80, 0.03]}, pose: [0, 0, 0.765, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.75]}, pose: [0.55, 0.35, 0.375, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.75]}, pose: [-0.55, 0.35, 0.375, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.75]}, pose: [0.55, -0.35, 0.375, 0, 0, 0]}
      - {box: {size: [0.05, 0.05, 0.75]}, pose: [-0.55, -0.35, 0.375, 0, 0, 0]}
  desk_120x60:                  # top face at 0.74 m
    class: desk
    parts:
      - {box: {size: [1.20, 0.60, 0.03]}, pose: [0, 0, 0.725, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.71]}, pose: [0.56, 0.26, 0.355, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.71]}, pose: [-0.56, 0.26, 0.355, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.71]}, pose: [0.56, -0.26, 0.355, 0, 0, 0]}
      - {box: {size: [0.04, 0.04, 0.71]}, pose: [-0.56, -0.26, 0.355, 0, 0, 0]}
  nightstand_45x40:             # top face at 0.60 m, drawer under the top, open below
    class: table
    parts:
      - {box: {size: [0.45, 0.40, 0.03]}, pose: [0, 0, 0.585, 0, 0, 0]}
      - {box: {size: [0.40, 0.35, 0.15]}, pose: [0, 0, 0.495, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.57]}, pose: [0.20, 0.175, 0.285, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.57]}, pose: [-0.20, 0.175, 0.285, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.57]}, pose: [0.20, -0.175, 0.285, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.57]}, pose: [-0.20, -0.175, 0.285, 0, 0, 0]}
  counter_240x60:               # kitchen counter, top face at 0.90 m, solid base, front on -y
    class: counter
    parts:
      - {box: {size: [2.40, 0.60, 0.04]}, pose: [0, 0, 0.88, 0, 0, 0]}
      - {box: {size: [2.40, 0.55, 0.86]}, pose: [0, 0.025, 0.43, 0, 0, 0]}
  chair:                        # faces +x (back on -x)
    class: chair
    parts:
      - {box: {size: [0.44, 0.44, 0.04]}, pose: [0, 0, 0.44, 0, 0, 0]}
      - {box: {size: [0.04, 0.44, 0.44]}, pose: [-0.20, 0, 0.68, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, 0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [0.19, -0.19, 0.21, 0, 0, 0]}
      - {box: {size: [0.03, 0.03, 0.42]}, pose: [-0.19, -0.19, 0.21, 0, 0, 0]}
  bookshelf_100x40x180:         # open shelf, opening faces +y
    class: shelf
    parts:
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.02, 0.40, 1.80]}, pose: [-0.49, 0, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.02, 1.80]}, pose: [0, -0.19, 0.90, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.05, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 0.60, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.20, 0, 0, 0]}
      - {box: {size: [0.96, 0.38, 0.02]}, pose: [0, 0.01, 1.79, 0, 0, 0]}
  bed_200x160:                  # head on -x
    class: bed
    parts:
      - {box: {size: [2.00, 1.60, 0.50]}, pose: [0, 0, 0.25, 0, 0, 0]}
      - {box: {size: [0.08, 1.60, 1.00]}, pose: [-1.04, 0, 0.50, 0, 0, 0]}

objects:
  - {name: floor, class: floor, box: {size: [14, 10, 0.05]}, pose: [7, 5, -0.025, 0, 0, 0]}
  - {class: wall, wall: {from: [0, 0], to: [14, 0], thickness: 0.15, height: 2.5}}
  - {class: wall, wall: {from: [14, 0], to: [14, 10], thickness: 0.15, height: 2.5}}
  - {class: wall, wall: {from: [14, 10], to: [0, 10], thickness: 0.15, height: 2.5}}
  - {class: wall, wall: {from: [0, 10], to: [0, 0], thickness: 0.15, height: 2.5}}
  # y = 6: doorways x 5.85-6.95 (bedroom), 9.05-10.15 (bathroom), 12.25-13.35 (hall)
  - {class: wall, wall: {from: [0, 6], to: [5.8, 6], thickness: 0.1, height: 2.5}}
  - {class: wall, wall: {from: [7.0, 6], to: [9.0, 6], thickness: 0.1, height: 2.5}}
  - {class: wall, wall: {from: [10.2, 6], to: [12.2, 6], thickness: 0.1, height: 2.5}}
  - {class: wall, wall: {from: [13.4, 6], to: [14, 6], thickness: 0.1, height: 2.5}}
  # living room | kitchen, opening y 3.05-4.35
  - {class: wall, wall: {from: [8, 0], to: [8, 3.0], thickness: 0.1, height: 2.5}}
  - {class: wall, wall: {from: [8, 4.4], to: [8, 6], thickness: 0.1, height: 2.5}}
  # bedroom | bathroom | hall
  - {class: wall, wall: {from: [7.5, 6], to: [7.5, 10], thickness: 0.1, height: 2.5}}
  - {class: wall, wall: {from: [11, 6], to: [11, 10], thickness: 0.1, height: 2.5}}

  # living room
  - {name: sofa, template: sofa_200x90, pose: [3.5, 1.0, 0, 0, 0, 0]}
  - {name: armchair, template: sofa_200x90, pose: [5.3, 2.1, 0, 0, 0, 1.5708], scale: [0.45, 1, 1]}
  - {name: coffee_table, template: coffee_table_100x55, pose: [3.5, 2.1, 0, 0, 0, 0]}
  - {name: tv_cabinet, class: cabinet, box: {size: [1.60, 0.40, 0.50]}, pose: [3.5, 5.7, 0.25, 0, 0, 0]}
  - {name: bookshelf, template: bookshelf_100x40x180, pose: [0.3, 3.5, 0, 0, 0, -1.5708]}

  # kitchen
  - {name: counter_1, template: counter_240x60, pose: [12.1, 0.4, 0, 0, 0, 3.1416]}
  - {name: counter_2, template: counter_240x60, pose: [13.6, 2.0, 0, 0, 0, -1.5708]}
  - {name: wall_cabinet, class: cabinet, box: {size: [2.40, 0.35, 0.70]}, pose: [12.1, 0.275, 1.85, 0, 0, 0]}
  - {name: fridge, class: furniture, box: {size: [0.70, 0.70, 1.80]}, pose: [13.55, 3.7, 0.9, 0, 0, 0]}
  - {name: kitchen_table, template: kitchen_table_120x80, pose: [10.5, 3.5, 0, 0, 0, 0]}
  - {name: chair_1, template: chair, pose: [10.2, 2.85, 0, 0, 0, 1.5708]}
  - {name: chair_2, template: chair, pose: [10.8, 2.85, 0, 0, 0, 1.5708]}
  - {name: chair_3, template: chair, pose: [10.2, 4.15, 0, 0, 0, -1.5708]}
  - {name: chair_4, template: chair, pose: [10.8, 4.15, 0, 0, 0, -1.5708]}

  # bedroom
  - {name: bed, template: bed_200x160, pose: [1.2, 8.2, 0, 0, 0, 0]}
  - {name: nightstand, template: nightstand_45x40, pose: [0.35, 9.3, 0, 0, 0, 0]}
  - {name: wardrobe, class: furniture, box: {size: [1.50, 0.60, 2.00]}, pose: [4.2, 9.6, 1.0, 0, 0, 0]}
  - {name: desk_1, template: desk_120x60, pose: [7.1, 8.5, 0, 0, 0, 1.5708]}
  - {name: chair_5, template: chair, pose: [6.55, 8.5, 0, 0, 0, 0]}

  # bathroom and hall
  - {name: bathtub, class: furniture, box: {size: [1.70, 0.75, 0.55]}, pose: [10.05, 9.5, 0.275, 0, 0, 0]}
  - {name: vanity, class: cabinet, box: {size: [1.00, 0.50, 0.85]}, pose: [8.1, 9.6, 0.425, 0, 0, 0]}
  - {name: shoe_cabinet, class: cabinet, box: {size: [1.00, 0.35, 1.00]}, pose: [12.5, 9.7, 0.5, 0, 0, 0]}
  - {name: coat_shelf, template: bookshelf_100x40x180, pose: [13.7, 7.8, 0, 0, 0, 1.5708]}

start_poses:
  A: [1.0, 1.0, 0.0]          # living room, south-west corner
  B: [4.0, 7.0, 0.0]          # bedroom, by the door
  C: [12.5, 4.8, 3.1416]      # kitchen, north-east
