#pragma once
/// @file mesh.h
/// Triangle meshes in the world frame W (metres; float vertices, what Embree takes) and the closed
/// primitives the world formats build (box, cylinder, sphere).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "vantage/core/geometry.h"

namespace vantage {

/// An indexed triangle mesh. Vertices in metres (float: what Embree takes).
struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;

  /// Appends `other` transformed by T (an affine map: pose times scale).
  void append(const TriangleMesh& other, const Eigen::Affine3d& T);
  /// Bounds of the vertices that triangles use (stray, unreferenced vertices are ignored).
  Aabb triangleBounds(uint32_t first = 0, uint32_t count = UINT32_MAX) const;
};

/// Closed primitive surfaces, centred on the origin (cylinder along z).
TriangleMesh makeBox(const Eigen::Vector3d& size_m);
TriangleMesh makeCylinder(double radius_m, double length_m, int segments = 32);
TriangleMesh makeSphere(double radius_m, int rings = 16, int segments = 32);

}  // namespace vantage
