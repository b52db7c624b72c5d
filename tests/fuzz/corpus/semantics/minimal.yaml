vantage_semantics: 1
containers:
  table: {height_m: [0.6, 0.9], area_m2: [0.1, 10]}
objects:
  mug: [table]
