#include "vantage/precompute/mesh.h"

#include <cmath>

namespace vantage {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Affine3d& T) {
  const auto base = static_cast<uint32_t>(vertices.size());
  // No reserve(size + n): reserving exactly the new size on every append makes loading N
  // objects quadratic; the vectors' own geometric growth keeps it linear.
  for (const auto& v : other.vertices) {
    const Eigen::Vector3d w = T * Eigen::Vector3d(v[0], v[1], v[2]);
    vertices.push_back(
        {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())});
  }
  // A mirroring transform (negative scale) flips winding; keep outward normals outward.
  const bool flip = T.linear().determinant() < 0;
  for (const auto& t : other.triangles) {
    if (flip)
      triangles.push_back({base + t[0], base + t[2], base + t[1]});
    else
      triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
}

Aabb TriangleMesh::triangleBounds(uint32_t first, uint32_t count) const {
  Aabb box;
  const size_t end = count == UINT32_MAX
                         ? triangles.size()
                         : std::min<size_t>(triangles.size(), size_t{first} + count);
  for (size_t i = first; i < end; ++i)
    for (uint32_t vi : triangles[i]) {
      const auto& v = vertices[vi];
      box.extend(Eigen::Vector3d(v[0], v[1], v[2]));
    }
  return box;
}

TriangleMesh makeBox(const Eigen::Vector3d& size_m) {
  TriangleMesh m;
  const Eigen::Vector3d h = size_m / 2;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({static_cast<float>((i & 1) ? h.x() : -h.x()),
                          static_cast<float>((i & 2) ? h.y() : -h.y()),
                          static_cast<float>((i & 4) ? h.z() : -h.z())});
  // Two triangles per face, counter-clockwise seen from outside.
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

TriangleMesh makeCylinder(double radius_m, double length_m, int segments) {
  TriangleMesh m;
  const float h = static_cast<float>(length_m / 2);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    const float x = static_cast<float>(radius_m * std::cos(a));
    const float y = static_cast<float>(radius_m * std::sin(a));
    m.vertices.push_back({x, y, -h});
    m.vertices.push_back({x, y, h});
  }
  const auto bottom = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, -h});
  m.vertices.push_back({0, 0, h});
  const uint32_t top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const uint32_t a0 = 2 * i, a1 = 2 * i + 1;
    const uint32_t b0 = 2 * ((i + 1) % segments), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({bottom, b0, a0});
    m.triangles.push_back({top, a1, b1});
  }
  return m;
}

TriangleMesh makeSphere(double radius_m, int rings, int segments) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, static_cast<float>(radius_m)});
  for (int r = 1; r < rings; ++r) {
    const double polar = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double az = 2 * M_PI * s / segments;
      m.vertices.push_back({static_cast<float>(radius_m * std::sin(polar) * std::cos(az)),
                            static_cast<float>(radius_m * std::sin(polar) * std::sin(az)),
                            static_cast<float>(radius_m * std::cos(polar))});
    }
  }
  const auto south = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, static_cast<float>(-radius_m)});
  auto ring = [&](int r, int s) {
    return 1 + static_cast<uint32_t>((r - 1) * segments + s % segments);
  };
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
    m.triangles.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  }
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      m.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  return m;
}

}  // namespace vantage
