#pragma once
/// @file camera.h
/// The depth camera: a pinhole model (Kinect v1 defaults) mounted on the robot at a height and a
/// downward pitch, and the test "does this camera, at this pose, see this point". Plain numbers,
/// no allocation: the same code runs in the CPU backends and on the GPU.
///
/// Frames: the world W is Z up. The camera C is the optical frame: x right, y down, z forward.
/// A viewpoint (x, y, yaw) puts the camera centre at (x, y, mount_height); its forward axis has
/// heading yaw and points pitch_down below the horizon (plus a per-orientation tilt).

#include <cmath>
#include <cstdint>

#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

struct PinholeCamera {
  int32_t width_px = 640, height_px = 480;
  double fx_px = 525.0, fy_px = 525.0, cx_px = 319.5, cy_px = 239.5;
  double min_range_m = 0.5, max_range_m = 4.0;  ///< along the optical axis (depth), as a Kinect
};

/// The rotation of one camera orientation: its axes in world coordinates.
struct CameraAxes {
  double right[3], down[3], forward[3];
};

/// Axes of a camera with heading yaw (rad, CCW from +x) pitched `pitch_down` (rad) below the
/// horizon. right = (sin yaw, -cos yaw, 0); down = forward × right.
VANTAGE_HOST_DEVICE inline CameraAxes cameraAxes(double yaw_rad, double pitch_down_rad) {
  CameraAxes a;
  const double cy = cos(yaw_rad), sy = sin(yaw_rad), cp = cos(pitch_down_rad),
               sp = sin(pitch_down_rad);
  a.forward[0] = cy * cp;
  a.forward[1] = sy * cp;
  a.forward[2] = -sp;
  a.right[0] = sy;
  a.right[1] = -cy;
  a.right[2] = 0.0;
  a.down[0] = a.forward[1] * a.right[2] - a.forward[2] * a.right[1];
  a.down[1] = a.forward[2] * a.right[0] - a.forward[0] * a.right[2];
  a.down[2] = a.forward[0] * a.right[1] - a.forward[1] * a.right[0];
  return a;
}

/// Projects v = p − camera centre (world frame, metres) into the image.
/// @param[out] u_px, v_px pixel coordinates (pixel centres at integers), depth_m the optical depth.
/// @return whether the point is in front of the camera (depth > 0).
VANTAGE_HOST_DEVICE inline bool project(const PinholeCamera& cam, const CameraAxes& ax,
                                        const double v[3], double* u_px, double* v_px,
                                        double* depth_m) {
  const double x = v[0] * ax.right[0] + v[1] * ax.right[1] + v[2] * ax.right[2];
  const double y = v[0] * ax.down[0] + v[1] * ax.down[1] + v[2] * ax.down[2];
  const double z = v[0] * ax.forward[0] + v[1] * ax.forward[1] + v[2] * ax.forward[2];
  *depth_m = z;
  if (!(z > 0.0)) return false;
  *u_px = cam.fx_px * x / z + cam.cx_px;
  *v_px = cam.fy_px * y / z + cam.cy_px;
  return true;
}

/// Whether the point at offset v from the camera centre projects inside the image (pixel areas
/// [-0.5, width - 0.5) × [-0.5, height - 0.5)) within the depth range. The image bounds are
/// tested multiplied through by the depth (no division: this runs for every pair in range).
VANTAGE_HOST_DEVICE inline bool inFrustum(const PinholeCamera& cam, const CameraAxes& ax,
                                          const double v[3]) {
  const double z = v[0] * ax.forward[0] + v[1] * ax.forward[1] + v[2] * ax.forward[2];
  if (!(z >= cam.min_range_m && z <= cam.max_range_m)) return false;
  const double x = cam.fx_px * (v[0] * ax.right[0] + v[1] * ax.right[1] + v[2] * ax.right[2]);
  const double y = cam.fy_px * (v[0] * ax.down[0] + v[1] * ax.down[1] + v[2] * ax.down[2]);
  return x >= (-0.5 - cam.cx_px) * z && x < (cam.width_px - 0.5 - cam.cx_px) * z &&
         y >= (-0.5 - cam.cy_px) * z && y < (cam.height_px - 0.5 - cam.cy_px) * z;
}

/// The unit world direction of the ray through pixel (u, v).
VANTAGE_HOST_DEVICE inline void pixelRay(const PinholeCamera& cam, const CameraAxes& ax,
                                         double u_px, double v_px, double dir[3]) {
  const double x = (u_px - cam.cx_px) / cam.fx_px, y = (v_px - cam.cy_px) / cam.fy_px;
  double n = 0.0;
  for (int i = 0; i < 3; ++i) {
    dir[i] = x * ax.right[i] + y * ax.down[i] + ax.forward[i];
    n += dir[i] * dir[i];
  }
  n = sqrt(n);
  for (int i = 0; i < 3; ++i) dir[i] /= n;
}

/// The largest Euclidean distance at which a point can still be in the frustum: the far plane's
/// corner, max_range / cos(half diagonal field of view).
VANTAGE_HOST_DEVICE inline double maxSeeingDistance(const PinholeCamera& cam) {
  const double hx = fmax(cam.cx_px + 0.5, cam.width_px - 0.5 - cam.cx_px) / cam.fx_px;
  const double hy = fmax(cam.cy_px + 0.5, cam.height_px - 0.5 - cam.cy_px) / cam.fy_px;
  return cam.max_range_m * sqrt(1.0 + hx * hx + hy * hy);
}

}  // namespace vantage::kernels
