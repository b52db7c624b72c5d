#pragma once
/// @file sensor_mount.h
/// The depth camera as a robot carries it: the pinhole model (kernels/camera.h), the height of
/// its optical centre above the floor and its downward pitch (plus the tilt settings of a
/// pan/tilt unit). One definition of the camera pose for the bake, the renderer and the runtime:
/// they must agree on it, or the observed cells would not be the baked ones.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/kernels/camera.h"

namespace vantage {

/// A pinhole camera as every record spells it (the bake's options, a robot profile, a render):
/// width_px, height_px, fx_px, fy_px, cx_px, cy_px, min_range_m, max_range_m.
nlohmann::json cameraJson(const kernels::PinholeCamera& c);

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

/// The checks of a camera and its mount that a bake's options (BakeOptions::isValid) and a robot
/// profile (RobotProfile::isValid) share, in that order. Each returns "" when the values can be
/// used, else why not, naming the fields as BakeOptions spells them.
/// The intrinsics and range: the bounds a bundle's reader accepts (bundle_format.cpp).
std::string cameraProblem(const kernels::PinholeCamera& camera);
/// At least one tilt, and each keeps the pitch (camera_pitch_down_deg + tilt) within ±90°.
std::string tiltsProblem(const std::vector<double>& tilts_deg, double camera_pitch_down_deg);
/// The robot's radius, the camera's height above the floor and its pitch.
std::string mountProblem(double robot_radius_m, double camera_height_m,
                         double camera_pitch_down_deg);

}  // namespace vantage
