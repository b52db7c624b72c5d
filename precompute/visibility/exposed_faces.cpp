// The occupancy map's exposed voxel faces as quads: the scene Embree casts occlusion and pixel
// rays against (embree, embree-pixel).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

#include "vantage/precompute/visibility.h"

namespace vantage {

QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes,
                      const std::vector<VoxelBox>& regions) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  // The bounds `u` of the regions' union clamped to the grid (the whole grid without regions).
  bool any = regions.empty();
  VoxelBox u;
  for (int a = 0; a < 3; ++a) u.hi[a] = g.size[a];
  if (!regions.empty()) {
    for (int a = 0; a < 3; ++a) {
      u.lo[a] = g.size[a];
      u.hi[a] = 0;
    }
    for (const VoxelBox& b : regions) {
      VoxelBox c;
      bool empty = false;
      for (int a = 0; a < 3; ++a) {
        c.lo[a] = std::clamp(b.lo[a], 0, g.size[a]);
        c.hi[a] = std::clamp(b.hi[a], 0, g.size[a]);
        empty = empty || c.lo[a] >= c.hi[a];
      }
      if (empty) continue;
      any = true;
      for (int a = 0; a < 3; ++a) {
        u.lo[a] = std::min(u.lo[a], c.lo[a]);
        u.hi[a] = std::max(u.hi[a], c.hi[a]);
      }
    }
  }
  if (!any) return {};
  // One byte per voxel of u and a layer around it (outside the grid: unknown). Bit 0: the voxel
  // blocks; bit 1: its faces are kept (it lies in a region).
  constexpr uint8_t kBlocks = 1, kKept = 2;
  const int lo[3] = {u.lo[0] - 1, u.lo[1] - 1, u.lo[2] - 1};
  const int px = u.hi[0] - u.lo[0] + 2, py = u.hi[1] - u.lo[1] + 2, pz = u.hi[2] - u.lo[2] + 2;
  std::vector<uint8_t> block(static_cast<size_t>(px) * py * pz, 0);
  auto at = [&](int i, int j, int k) -> size_t {  // grid indices, lo - 1 .. hi
    return (static_cast<size_t>(k - lo[2]) * py + (j - lo[1])) * px + (i - lo[0]);
  };
  tbb::parallel_for(lo[2], lo[2] + pz, [&](int k) {
    for (int j = lo[1]; j < lo[1] + py; ++j)
      for (int i = lo[0]; i < lo[0] + px; ++i) {
        bool blocks = unknown_occludes;
        if (g.contains(i, j, k)) {
          const int64_t idx = g.index(i, j, k);
          blocks = map.occupied(idx) || (unknown_occludes && !map.free(idx));
        }
        block[at(i, j, k)] = blocks ? kBlocks : 0;
      }
  });
  // Kept: every voxel without regions (the layer outside the grid too: rays that leave the map
  // meet it); with regions, their voxels, outside the grid only where a region reaches out.
  if (regions.empty()) {
    for (uint8_t& b : block) b |= kKept;
  } else {
    for (const VoxelBox& b : regions) {
      int m0[3], m1[3];
      for (int a = 0; a < 3; ++a) {
        m0[a] = std::max(b.lo[a], lo[a]);
        m1[a] = std::min(b.hi[a], u.hi[a] + 1);
      }
      for (int k = m0[2]; k < m1[2]; ++k)
        for (int j = m0[1]; j < m1[1]; ++j)
          for (int i = m0[0]; i < m1[0]; ++i) block[at(i, j, k)] |= kKept;
    }
  }
  const size_t stride[3] = {1, static_cast<size_t>(px), static_cast<size_t>(px) * py};
  // Planes of every axis are independent: extract and merge each in parallel, then concatenate.
  struct Plane {
    int a, p;
  };
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a)
    for (int p = u.lo[a]; p <= u.hi[a]; ++p) planes.push_back({a, p});
  std::vector<QuadMesh> parts(planes.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t n) {
    const int a = planes[n].a, p = planes[n].p;
    const int ua = (a + 1) % 3, wa = (a + 2) % 3;
    const int u0 = u.lo[ua], w0 = u.lo[wa];
    const int nu = u.hi[ua] - u0, nw = u.hi[wa] - w0;
    std::vector<uint8_t> mask(static_cast<size_t>(nu) * nw);
    QuadMesh& mesh = parts[n];
    const double plane = g.origin_m[a] + p * r;
    for (int side = 0; side < 2; ++side) {
      // side 0: the +a face of voxel p-1; side 1: the -a face of voxel p.
      for (int cw = 0; cw < nw; ++cw) {
        int vl[3];
        vl[a] = p - 1;
        vl[ua] = u0;
        vl[wa] = w0 + cw;
        const uint8_t* lo_row = block.data() + at(vl[0], vl[1], vl[2]);
        const uint8_t* from = side == 0 ? lo_row : lo_row + stride[a];
        const uint8_t* to = side == 0 ? lo_row + stride[a] : lo_row;
        uint8_t* m = mask.data() + static_cast<size_t>(cw) * nu;
        const size_t su = stride[ua];
        for (int cu = 0; cu < nu; ++cu)
          m[cu] =
              (from[cu * su] & (kBlocks | kKept)) == (kBlocks | kKept) && !(to[cu * su] & kBlocks);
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
          const double qu0 = g.origin_m[ua] + (u0 + cu) * r, qu1 = qu0 + du * r;
          const double qw0 = g.origin_m[wa] + (w0 + cw) * r, qw1 = qw0 + dw * r;
          const auto base = static_cast<uint32_t>(mesh.vertices.size());
          const double corners[4][2] = {{qu0, qw0}, {qu1, qw0}, {qu1, qw1}, {qu0, qw1}};
          for (const auto& c : corners) {
            std::array<float, 3> v{};
            v[a] = static_cast<float>(plane);
            v[ua] = static_cast<float>(c[0]);
            v[wa] = static_cast<float>(c[1]);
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
