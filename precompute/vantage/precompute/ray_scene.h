#pragma once
/// @file ray_scene.h
/// The one wrapper around Embree: a static triangle scene and batched closest-hit queries.
/// No Embree type appears here (pimpl).

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "vantage/precompute/mesh.h"

namespace vantage {

/// Axis-aligned quads (voxel faces), 4 vertices each, counter-clockwise seen from outside.
struct QuadMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<uint32_t, 4>> quads;
};

class RayScene {
 public:
  /// Builds a BVH over the mesh's triangles. @throws Error when Embree fails.
  explicit RayScene(const TriangleMesh& mesh);
  /// Builds a BVH over quads (an occupancy map's exposed voxel faces).
  explicit RayScene(const QuadMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Closest hit of n rays. origins and directions are n×3 floats (directions unit length);
  /// t_hit[i] receives the hit distance (metres) or +inf when ray i hits nothing within t_max.
  /// Thread-safe: many threads may call it at once.
  void intersect(const float* origins, const float* directions, int n, float t_max,
                 float* t_hit) const;
  /// The closest hit of a ray: distance, the surface's geometric normal (unit length, facing
  /// whichever side the triangle's winding gives; compare with the ray to get the incidence) and
  /// the triangle's index in the mesh.
  struct Hit {
    float t = INFINITY;  ///< metres along the unit direction; +inf: no hit within t_max
    float normal[3] = {0, 0, 0};
    uint32_t primitive = UINT32_MAX;
  };
  /// Closest hits of n rays in packets of packetWidth() rays: order the rays so that each run of
  /// 16 is coherent (a 4×4 pixel tile of one camera), which is what makes packets fast.
  /// Thread-safe.
  void intersect(const float* origins, const float* directions, int n, float t_max,
                 Hit* hits) const;
  /// Whether each segment origin + t·direction, t ∈ [0, t_far[i]], is blocked (1) or clear (0).
  /// Directions need not be unit length; t_far is in their units. Thread-safe.
  void occluded(const float* origins, const float* directions, const float* t_far, int n,
                uint8_t* blocked) const;

  /// Rays per packet in the packet queries: the widest Embree runs natively on this CPU (16 with
  /// AVX-512, 8 with AVX2, else 4), or VANTAGE_EMBREE_PACKET's 4, 8 or 16.
  int packetWidth() const;
  /// The packet width a scene built now would take (packetWidth()'s choice, on a throwaway
  /// Embree device): for benchmarks' labels.
  static int defaultPacketWidth();

  struct Impl;  ///< opaque: the Embree device and scene

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
