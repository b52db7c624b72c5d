# The unmodified TurtleBot 2: the Kinect on the Kobuki's lowest plate, 0.3 m above the floor,
# looking level (turtlebot_description's turtlebot_properties.urdf.xacro: cam_pz = 0.287 m above base_link).
# It cannot see a table top (every top above 0.3 m faces away from it): the bake's coverage
# ceiling says so, and names the camera height as the cause.
vantage_robot: 1
name: turtlebot2_stock
description: TurtleBot 2 (Kobuki) with its Kinect v1 as shipped, 0.3 m high, level
camera:
  model: Microsoft Kinect v1
  width_px: 640
  height_px: 480
  fx_px: 525.0
  fy_px: 525.0
  cx_px: 319.5
  cy_px: 239.5
  min_range_m: 0.5
  max_range_m: 4.0
mount:
  height_m: 0.30
  pitch_down_deg: 0.0
  tilts_deg: [0.0]
  tilt_speed_radps: 1.0
base:
  radius_m: 0.18
  linear_speed_mps: 0.3
  angular_speed_radps: 0.6
dwell_s: 1.0
