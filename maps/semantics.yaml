# Which surfaces objects are found on (paper §3, Fig. 2). A container class is a band of top-face
# heights above z = 0 (the floor) and a range of areas; a connected horizontal surface takes the
# first class (in this order) whose band and area range fit. Heights are those of the top voxel
# face, i.e. the true top rounded up to a multiple of the map resolution (a 0.74 m desk is 0.75 m
# at 5 cm). From a 3D map alone a desk and a table of the same height are the same thing, so the
# classes here are by height; chair seats (0.45-0.5 m, < 0.3 m²) fall below coffee_table's area.
vantage_semantics: 1
clearance_m: 0.30            # free space needed above a surface cell
max_object_height_m: 0.25    # objects up to this tall standing on a surface do not hide its cells
containers:
  coffee_table: {height_m: [0.30, 0.55], area_m2: [0.35, 4.0]}
  table:        {height_m: [0.60, 0.85], area_m2: [0.20, 12.0]}
  counter:      {height_m: [0.85, 1.00], area_m2: [0.30, 15.0]}
  high_table:   {height_m: [1.00, 1.15], area_m2: [0.15, 4.0]}
# Each object: the container classes it is found on, as a list (each class as likely) or as
# weights (how likely the object is on a container of that class; relative, spread evenly over
# the class's cells). The weights are what `--object NAME` makes the expected_time policy's prior
# and what every result's expected time to find is over. They are set by hand, as the paper's
# object -> container table was (its Fig. 2), not measured.
objects:
  coffee_mug:   {table: 0.5, counter: 0.35, coffee_table: 0.15}
  mug:          {table: 0.5, counter: 0.35, coffee_table: 0.15}
  water_bottle: {table: 0.45, counter: 0.35, high_table: 0.2}
  glue_bottle:  [table]
  soda_can:     [table, counter, coffee_table, high_table]
  tetrapack:    [counter, table]
  cube:         [table, coffee_table]
  cap:          [table, coffee_table, high_table]
# Containers the map does not show (drawn by hand in the map frame, metres), each with all four
# fields, e.g.:
# hand_containers:
#   - {name: kitchen_island, class: counter, height_m: 0.90,
#      polygon: [[1.0, 2.0], [2.2, 2.0], [2.2, 2.8], [1.0, 2.8]]}
