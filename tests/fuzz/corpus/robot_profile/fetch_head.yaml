# A tall mobile manipulator's head camera, after the Fetch robot: a PrimeSense Carmine 1.09 in
# a pan/tilt head on a lifting torso, the optical centre 1.10 m (torso down) to 1.49 m (torso
# up) above the floor.
#
# Assumed: the torso half up, camera at 1.30 m; the head pitched 30° down with three tilt
# settings (15°, 30° and 45° down), baked as separate orientations of each position; the head
# tilts at 1 rad/s while the base turns. Intrinsics: Fetch's published head camera_info at VGA
# (fx = fy ≈ 554). Range: the Carmine 1.09 is a short-range sensor (best 0.35-1.4 m); it returns
# depth to about 3 m at lower accuracy, which we keep. Heights per orientation (moving the
# torso between views) are not baked: one camera height per bake.
vantage_robot: 1
name: fetch_head
description: Fetch-like mobile manipulator, head camera at 1.3 m, tilts 15-45 deg down
camera:
  model: PrimeSense Carmine 1.09 (short range)
  width_px: 640
  height_px: 480
  fx_px: 554.25
  fy_px: 554.25
  cx_px: 319.5
  cy_px: 239.5
  min_range_m: 0.35
  max_range_m: 3.0
mount:
  height_m: 1.30
  pitch_down_deg: 30.0
  tilts_deg: [-15.0, 0.0, 15.0]
  tilt_speed_radps: 1.0
base:
  radius_m: 0.30            # Fetch's base is 0.56 m across; 0.30 keeps a margin
  linear_speed_mps: 0.5
  angular_speed_radps: 1.0
dwell_s: 1.0
