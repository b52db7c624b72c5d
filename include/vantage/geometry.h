#pragma once
/// @file geometry.h
/// Poses, transforms and triangle meshes in the world frame W (Z up, metres, radians).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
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

/// An indexed triangle mesh. Vertices in metres (float: what Embree takes).
struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;

  /// Appends `other` transformed by T (an affine map: pose times scale).
  void append(const TriangleMesh& other, const Eigen::Affine3d& T);
  /// Bounds of the vertices that triangles use (stray, unreferenced vertices are ignored).
  Aabb triangleBounds(uint32_t first = 0, uint32_t count = UINT32_MAX) const;
};

/// Whether (x, y) lies inside the polygon (even-odd rule; vertices in order, ≥ 3).
bool insidePolygon(const std::vector<std::array<double, 2>>& polygon, double x, double y);

/// Closed primitive surfaces, centred on the origin (cylinder along z).
TriangleMesh makeBox(const Eigen::Vector3d& size_m);
TriangleMesh makeCylinder(double radius_m, double length_m, int segments = 32);
TriangleMesh makeSphere(double radius_m, int rings = 16, int segments = 32);

}  // namespace vantage
