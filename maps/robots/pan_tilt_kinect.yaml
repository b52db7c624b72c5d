# A base with a pan/tilt unit carrying a Kinect v1 at 1.0 m (a TurtleBot-class base with a
# Dynamixel or FLIR PTU on a mast). The base does the panning (the bake's K yaws); the unit
# tilts the camera to four settings, 10°, 20°, 35° and 50° down: near low tables and far high
# ones from the same position. The unit tilts at 1.5 rad/s while the base turns.
vantage_robot: 1
name: pan_tilt_kinect
description: Kinect v1 on a pan/tilt unit at 1.0 m, tilts 10-50 deg down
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
  height_m: 1.0
  pitch_down_deg: 20.0
  tilts_deg: [-10.0, 0.0, 15.0, 30.0]
  tilt_speed_radps: 1.5
base:
  radius_m: 0.18
  linear_speed_mps: 0.3
  angular_speed_radps: 0.6
dwell_s: 1.0
