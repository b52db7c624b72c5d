#pragma once
/// @file geometry.h
/// Poses, rigid transforms, boxes and polygons in the world frame W (Z up, metres, radians).

#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace vantage {

/// A 6-DoF pose as SDF writes it: x y z (m), roll pitch yaw (rad), fixed-axis RPY:
/// R = Rz(yaw) * Ry(pitch) * Rx(roll).
struct Pose6 {
  double x_m = 0, y_m = 0, z_m = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
};

/// A robot pose on the floor: x, y (m) and heading yaw (rad, counter-clockwise from +x).
struct Pose2 {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

/// The rigid transform of a pose: T = Translation(x, y, z) * Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Isometry3d poseToTransform(const Pose6& p);

/// Axis-aligned bounding box; empty when min > max.
struct Aabb {
  Eigen::Vector3d min{1e300, 1e300, 1e300};
  Eigen::Vector3d max{-1e300, -1e300, -1e300};
  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    if (!b.empty()) {
      extend(b.min);
      extend(b.max);
    }
  }
};

/// Convex hull of 2D points (Andrew's monotone chain), counter-clockwise, duplicates removed.
std::vector<std::array<double, 2>> convexHull(std::vector<std::array<double, 2>> points);
/// Area of a simple polygon (shoelace formula; vertices in order, either orientation).
double polygonArea(const std::vector<std::array<double, 2>>& polygon);
/// Whether (x, y) lies inside the polygon (even-odd rule; vertices in order, ≥ 3).
bool insidePolygon(const std::vector<std::array<double, 2>>& polygon, double x, double y);

}  // namespace vantage
