#pragma once
/// @file point_cloud.h
/// A depth frame as the stages exchange it, with no PCL type: an organized (width × height) or
/// unorganized (height 1) list of points, NaN where the sensor had no return, and the pose of the
/// sensor in the cloud's own frame (PCD's VIEWPOINT: identity for a cloud in the camera frame,
/// the camera pose for a cloud registered into the map).
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vantage {

struct PointCloud {
  int32_t width = 0, height = 0;             ///< organized when height > 1
  std::vector<std::array<float, 3>> points;  ///< row-major, width × height; NaN = no return
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  ///< VIEWPOINT

  size_t size() const { return points.size(); }
  bool organized() const { return height > 1; }
  /// Points with all three coordinates finite.
  size_t finiteCount() const;
};

/// Whether a point has all three coordinates finite.
inline bool isFinitePoint(const std::array<float, 3>& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace vantage
