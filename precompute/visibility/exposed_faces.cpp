// The occupancy map's exposed voxel faces as quads: the scene Embree casts occlusion and pixel
// rays against (embree, embree-pixel).
#include <tbb/parallel_for.h>

#include <vector>

#include "vantage/precompute/visibility.h"

namespace vantage {

QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  // One byte per voxel, padded by a layer of "outside" (unknown) on every side.
  const int px = g.size[0] + 2, py = g.size[1] + 2, pz = g.size[2] + 2;
  std::vector<uint8_t> block(static_cast<size_t>(px) * py * pz, unknown_occludes ? 1 : 0);
  auto at = [&](int i, int j, int k) -> size_t {
    return (static_cast<size_t>(k) * py + j) * px + i;
  };
  tbb::parallel_for(0, g.size[2], [&](int k) {
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int64_t idx = g.index(i, j, k);
        block[at(i + 1, j + 1, k + 1)] = map.occupied(idx) || (unknown_occludes && !map.free(idx));
      }
  });
  // Planes of every axis are independent: extract and merge each in parallel, then concatenate.
  struct Plane {
    int a, p;
  };
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a)
    for (int p = 0; p <= g.size[a]; ++p) planes.push_back({a, p});
  std::vector<QuadMesh> parts(planes.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t n) {
    const int a = planes[n].a, p = planes[n].p;
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    const int nu = g.size[u], nw = g.size[w];
    std::vector<uint8_t> mask(static_cast<size_t>(nu) * nw);
    QuadMesh& mesh = parts[n];
    const double plane = g.origin_m[a] + p * r;
    for (int side = 0; side < 2; ++side) {
      // side 0: the +a face of voxel p-1; side 1: the -a face of voxel p (padded indices +1).
      for (int cw = 0; cw < nw; ++cw)
        for (int cu = 0; cu < nu; ++cu) {
          int lo[3], hi[3];
          lo[a] = p;
          hi[a] = p + 1;
          lo[u] = hi[u] = cu + 1;
          lo[w] = hi[w] = cw + 1;
          const bool bl = block[at(lo[0], lo[1], lo[2])], bh = block[at(hi[0], hi[1], hi[2])];
          mask[static_cast<size_t>(cw) * nu + cu] = side == 0 ? (bl && !bh) : (bh && !bl);
        }
      // Greedy merge of coplanar faces into rectangles: fewer, larger quads for Embree.
      for (int cw = 0; cw < nw; ++cw)
        for (int cu = 0; cu < nu; ++cu) {
          if (!mask[static_cast<size_t>(cw) * nu + cu]) continue;
          int du = 1;
          while (cu + du < nu && mask[static_cast<size_t>(cw) * nu + cu + du]) ++du;
          int dw = 1;
          for (bool full = true; cw + dw < nw && full; dw += full ? 1 : 0)
            for (int x = 0; x < du; ++x)
              if (!mask[static_cast<size_t>(cw + dw) * nu + cu + x]) {
                full = false;
                break;
              }
          for (int y = 0; y < dw; ++y)
            for (int x = 0; x < du; ++x) mask[static_cast<size_t>(cw + y) * nu + cu + x] = 0;
          const double u0 = g.origin_m[u] + cu * r, u1 = u0 + du * r;
          const double w0 = g.origin_m[w] + cw * r, w1 = w0 + dw * r;
          const auto base = static_cast<uint32_t>(mesh.vertices.size());
          const double corners[4][2] = {{u0, w0}, {u1, w0}, {u1, w1}, {u0, w1}};
          for (const auto& c : corners) {
            std::array<float, 3> v{};
            v[a] = static_cast<float>(plane);
            v[u] = static_cast<float>(c[0]);
            v[w] = static_cast<float>(c[1]);
            mesh.vertices.push_back(v);
          }
          if (side == 0)
            mesh.quads.push_back({base, base + 1, base + 2, base + 3});
          else
            mesh.quads.push_back({base, base + 3, base + 2, base + 1});
        }
    }
  });
  QuadMesh mesh;
  for (const auto& part : parts) {
    const auto base = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const auto& q : part.quads)
      mesh.quads.push_back({base + q[0], base + q[1], base + q[2], base + q[3]});
  }
  return mesh;
}

}  // namespace vantage
