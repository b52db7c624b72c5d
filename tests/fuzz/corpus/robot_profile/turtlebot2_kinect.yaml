# The paper's platform: a TurtleBot 2 (Kobuki base) with a Microsoft Kinect v1, modified.
#
# Assumed mount: the Kinect raised on a mast to 1.0 m, pitched 20° down. Why: the stock
# TurtleBot 2 carries the Kinect on its lowest plate, about 0.3 m above the floor
# (turtlebot_description's turtlebot_properties.urdf.xacro: cam_pz = 0.287 m above base_link, pitch 0).
# A camera below a table top cannot see it at all (the top faces away from it), so the paper's
# "modified Turtlebot" (its Fig. 13) must carry the Kinect higher; 1.0 m with 20° down sees
# 0.7-0.8 m tables from 0.6 m to about 3 m away at more than 5° above their plane.
# turtlebot2_stock.yaml beside this file is the unmodified robot, for comparison.
vantage_robot: 1
name: turtlebot2_kinect
description: TurtleBot 2 (Kobuki) with a Kinect v1 on a 1.0 m mast, 20 deg down (the paper's modified TurtleBot)
camera:
  model: Microsoft Kinect v1 (640x480 depth, 57 x 43 deg)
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
  tilts_deg: [0.0]          # fixed
  tilt_speed_radps: 1.0     # unused with one tilt
base:
  radius_m: 0.18            # Kobuki: 351.5 mm diameter
  linear_speed_mps: 0.3     # a cautious navigation speed (Kobuki's maximum is 0.7 m/s)
  angular_speed_radps: 0.6
dwell_s: 1.0                # stop, let the cloud settle, take the view
