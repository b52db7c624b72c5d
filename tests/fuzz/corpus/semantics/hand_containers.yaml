vantage_semantics: 1
clearance_m: 0.25
max_object_height_m: 0.2
containers:
  shelf: {height_m: [1.2, 1.6], area_m2: [0.1, 2.0]}
objects:
  cap: [shelf, hand_desk]
hand_containers:
  - name: hand_desk_1
    class: hand_desk
    height_m: 0.74
    polygon: [[0, 0], [1.2, 0], [1.2, 0.6], [0, 0.6]]
