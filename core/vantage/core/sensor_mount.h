#pragma once
/// @file sensor_mount.h
/// The depth camera as a robot carries it: the pinhole model (kernels/camera.h), the height of
/// its optical centre above the floor and its downward pitch (plus the tilt settings of a
/// pan/tilt unit). One definition of the camera pose for the bake, the renderer and the runtime:
/// they must agree on it, or the observed cells would not be the baked ones.
#include <Eigen/Geometry>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/kernels/camera.h"

namespace vantage {

struct CameraMount {
  kernels::PinholeCamera camera;       ///< Kinect v1 defaults
  double height_m = 1.0;               ///< optical centre above the floor
  double pitch_down_deg = 20.0;        ///< below the horizon
  std::vector<double> tilts_deg{0.0};  ///< extra tilts added to the pitch, per setting
  double floor_height_m = 0.0;         ///< the floor in the map frame

  /// T_map_camera: the optical frame (x right, y down, z forward) of the camera on a robot at
  /// `robot`, tilted by `tilt_deg` more than the pitch. Its columns are kernels::cameraAxes.
  Eigen::Isometry3d cameraInMap(const Pose2& robot, double tilt_deg = 0.0) const;
};

}  // namespace vantage
