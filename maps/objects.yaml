# Tabletop objects `vantage render --object NAME@...` can place, from ../shared/data/objects
# (see its SOURCES.md for origins and licences). Each mesh is brought to metres and Z up (`scale`,
# `up`), then stood on z = 0 and centred on its bounding box in x and y, so a placement's (x, y)
# is the middle of the object's footprint and its base touches the container's top.
# `class` is the recognition class (the semantics' object names). Primitives need no file:
#   box:LxWxH, cylinder:RxH, sphere:R (metres), e.g. box:0.07x0.07x0.2.
vantage_objects: 1
objects:
  mug:             {class: mug,          file: mujoco_mug/mug.obj, scale: 0.01, up: y}
  coke_can:        {class: soda_can,     file: gazebo/coke_can/meshes/coke_can.dae}
  soup_can:        {class: soda_can,     file: ycb_drake/005_tomato_soup_can_textured.obj}
  mustard_bottle:  {class: water_bottle, file: ycb_drake/006_mustard_bottle_textured.obj}
  cracker_box:     {class: tetrapack,    file: ycb_drake/003_cracker_box_textured.obj}
  sugar_box:       {class: tetrapack,    file: ycb_drake/004_sugar_box_textured.obj}
  gelatin_box:     {class: tetrapack,    file: ycb_drake/009_gelatin_box_textured.obj}
  potted_meat_can: {class: coffee_can,   file: ycb_drake/010_potted_meat_can_textured.obj}
  master_chef_can: {class: coffee_can,   file: ycb_pybullet/YcbMasterChefCan/textured_simple_reoriented.obj}
  foam_brick:      {class: cube,         file: ycb_pybullet/YcbFoamBrick/textured_simple_reoriented.obj}
  bowl:            {class: bowl,         file: gazebo/bowl/meshes/bowl.dae}
  plastic_cup:     {class: cup,          file: gazebo/plastic_cup/meshes/plastic_cup.dae}
  wood_cube_5cm:   {class: cube,         primitive: box:0.05x0.05x0.05}
  wood_cube_7_5cm: {class: cube,         primitive: box:0.075x0.075x0.075}
  beer:            {class: water_bottle, primitive: cylinder:0.055x0.23}
