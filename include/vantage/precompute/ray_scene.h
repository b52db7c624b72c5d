#pragma once
/// @file ray_scene.h
/// The one wrapper around Embree: a static triangle scene and batched closest-hit queries.
/// No Embree type appears here (pimpl).

#include <cstdint>
#include <limits>
#include <memory>

#include "vantage/geometry.h"

namespace vantage {

class RayScene {
 public:
  /// Builds a BVH over the mesh's triangles. @throws Error when Embree fails.
  explicit RayScene(const TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Closest hit of n rays. origins and directions are n×3 floats (directions unit length);
  /// t_hit[i] receives the hit distance (metres) or +inf when ray i hits nothing within t_max.
  /// Thread-safe: many threads may call it at once.
  void intersect(const float* origins, const float* directions, int n, float t_max,
                 float* t_hit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
