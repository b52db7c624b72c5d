// The occupancy map's exposed voxel faces as quads: the scene Embree casts occlusion and pixel
// rays against (embree, embree-pixel).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include "vantage/precompute/visibility.h"

namespace vantage {

namespace {

/// The bounds of the regions' union clamped to the grid (the whole grid without regions);
/// nullopt when every region is empty.
std::optional<VoxelBox> regionsBounds(const kernels::GridGeometry& g,
                                      const std::vector<VoxelBox>& regions) {
  VoxelBox u;
  for (int a = 0; a < 3; ++a) u.hi[a] = g.size[a];
  if (regions.empty()) return u;
  bool any = false;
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
  if (!any) return std::nullopt;
  return u;
}

constexpr uint8_t kBlocks = 1, kKept = 2;

/// One byte per voxel of the bounds u and a layer around it (outside the grid: unknown). Bit 0:
/// the voxel blocks; bit 1: its faces are kept (it lies in a region).
struct BlockFlags {
  VoxelBox u;
  int lo[3];
  int px, py, pz;
  std::vector<uint8_t> flags;
  BlockFlags(const VoxelBox& bounds)
      : u(bounds),
        lo{u.lo[0] - 1, u.lo[1] - 1, u.lo[2] - 1},
        px(u.hi[0] - u.lo[0] + 2),
        py(u.hi[1] - u.lo[1] + 2),
        pz(u.hi[2] - u.lo[2] + 2),
        flags(static_cast<size_t>(px) * py * pz, 0) {}
  size_t at(int i, int j, int k) const {  // grid indices, lo - 1 .. hi
    return (static_cast<size_t>(k - lo[2]) * py + (j - lo[1])) * px + (i - lo[0]);
  }
};

/// Kept: every voxel without regions (the layer outside the grid too: rays that leave the map
/// meet it); with regions, their voxels, outside the grid only where a region reaches out.
void fillBlockFlags(const VoxelMap& map, bool unknown_occludes,
                    const std::vector<VoxelBox>& regions, BlockFlags* bf) {
  const auto& g = map.grid();
  const VoxelBox& u = bf->u;
  const int* lo = bf->lo;
  const uint8_t kept_everywhere = regions.empty() ? kKept : 0;
  tbb::parallel_for(lo[2], lo[2] + bf->pz, [&](int k) {
    for (int j = lo[1]; j < lo[1] + bf->py; ++j) {
      uint8_t* row = bf->flags.data() + bf->at(lo[0], j, k);
      const bool row_in_grid = j >= 0 && j < g.size[1] && k >= 0 && k < g.size[2];
      for (int i = lo[0]; i < lo[0] + bf->px; ++i) {
        bool blocks = unknown_occludes;
        if (row_in_grid && i >= 0 && i < g.size[0]) {
          const int64_t idx = g.index(i, j, k);
          blocks = map.occupied(idx) || (unknown_occludes && !map.free(idx));
        }
        row[i - lo[0]] = (blocks ? kBlocks : 0) | kept_everywhere;
      }
    }
    for (const VoxelBox& b : regions) {
      if (k < std::max(b.lo[2], lo[2]) || k >= std::min(b.hi[2], u.hi[2] + 1)) continue;
      const int i0 = std::max(b.lo[0], lo[0]), i1 = std::min(b.hi[0], u.hi[0] + 1);
      const int j0 = std::max(b.lo[1], lo[1]), j1 = std::min(b.hi[1], u.hi[1] + 1);
      for (int j = j0; j < j1; ++j) {
        uint8_t* row = bf->flags.data() + bf->at(lo[0], j, k);
        for (int i = i0; i < i1; ++i) row[i - lo[0]] |= kKept;
      }
    }
  });
}

/// The faces of one plane p of axis a, on its two sides: side 0 the +a faces of the voxels at
/// p-1, side 1 the -a faces of those at p; nu × nw cells over the plane's in-plane axes, cyclic
/// (û × ŵ = +â). The greedy merge grows rectangles along u first. The y planes merged along x
/// first instead (the block's rows, a faster read) gave Embree a scene whose rays ran 10-15%
/// slower on fr_079 (bench_bake, two alternating rounds) for no faster extraction.
struct PlaneFaces {
  int a, p, ua, wa, u0, w0, nu, nw;
  std::vector<uint8_t> masks[2];
  bool any[2] = {false, false};
};
PlaneFaces planeFaces(const BlockFlags& bf, int a, int p) {
  PlaneFaces f;
  f.a = a;
  f.p = p;
  f.ua = (a + 1) % 3;
  f.wa = (a + 2) % 3;
  f.u0 = bf.u.lo[f.ua];
  f.w0 = bf.u.lo[f.wa];
  f.nu = bf.u.hi[f.ua] - f.u0;
  f.nw = bf.u.hi[f.wa] - f.w0;
  const size_t stride[3] = {1, static_cast<size_t>(bf.px), static_cast<size_t>(bf.px) * bf.py};
  for (auto& m : f.masks) m.resize(static_cast<size_t>(f.nu) * f.nw);
  const size_t su = stride[f.ua];
  for (int cw = 0; cw < f.nw; ++cw) {
    int vl[3];
    vl[a] = p - 1;
    vl[f.ua] = f.u0;
    vl[f.wa] = f.w0 + cw;
    const uint8_t* below = bf.flags.data() + bf.at(vl[0], vl[1], vl[2]);
    const uint8_t* above = below + stride[a];
    uint8_t* m0 = f.masks[0].data() + static_cast<size_t>(cw) * f.nu;
    uint8_t* m1 = f.masks[1].data() + static_cast<size_t>(cw) * f.nu;
    uint8_t or0 = 0, or1 = 0;
    for (int cu = 0; cu < f.nu; ++cu) {
      const uint8_t lo_v = below[cu * su], hi_v = above[cu * su];
      m0[cu] = (lo_v & (kBlocks | kKept)) == (kBlocks | kKept) && !(hi_v & kBlocks);
      m1[cu] = (hi_v & (kBlocks | kKept)) == (kBlocks | kKept) && !(lo_v & kBlocks);
      or0 |= m0[cu];
      or1 |= m1[cu];
    }
    f.any[0] = f.any[0] || or0;
    f.any[1] = f.any[1] || or1;
  }
  return f;
}

/// The quad of the rectangle of cells [cu, cu + du) × [cw, cw + dw) on one side of the plane,
/// counter-clockwise seen from outside (the face's normal is +a on side 0).
void addQuad(const kernels::GridGeometry& g, const PlaneFaces& f, int side, int cu, int cw, int du,
             int dw, QuadMesh* mesh) {
  const double r = g.resolution_m;
  const double plane = g.origin_m[f.a] + f.p * r;
  const double qu0 = g.origin_m[f.ua] + (f.u0 + cu) * r, qu1 = qu0 + du * r;
  const double qw0 = g.origin_m[f.wa] + (f.w0 + cw) * r, qw1 = qw0 + dw * r;
  const auto base = static_cast<uint32_t>(mesh->vertices.size());
  const double corners[4][2] = {{qu0, qw0}, {qu1, qw0}, {qu1, qw1}, {qu0, qw1}};
  for (const auto& c : corners) {
    std::array<float, 3> v{};
    v[f.a] = static_cast<float>(plane);
    v[f.ua] = static_cast<float>(c[0]);
    v[f.wa] = static_cast<float>(c[1]);
    mesh->vertices.push_back(v);
  }
  if (side == 0)
    mesh->quads.push_back({base, base + 1, base + 2, base + 3});
  else
    mesh->quads.push_back({base, base + 3, base + 2, base + 1});
}

/// Greedy merge of one side's coplanar faces into rectangles: fewer, larger quads for Embree.
void mergeFaces(const kernels::GridGeometry& g, PlaneFaces* f, int side, QuadMesh* mesh) {
  const int nu = f->nu, nw = f->nw;
  uint8_t* mask = f->masks[side].data();
  for (int cw = 0; cw < nw; ++cw) {
    uint8_t* row = mask + static_cast<size_t>(cw) * nu;
    for (int cu = 0; cu < nu; ++cu) {
      // Eight empty cells at a time (most of a plane has no face).
      if (cu + 8 <= nu) {
        uint64_t eight;
        std::memcpy(&eight, row + cu, 8);
        if (!eight) {
          cu += 7;
          continue;
        }
      }
      if (!row[cu]) continue;
      int du = 1;
      while (cu + du < nu && row[cu + du]) ++du;
      int dw = 1;
      for (bool full = true; cw + dw < nw && full; dw += full ? 1 : 0)
        for (int x = 0; x < du; ++x)
          if (!mask[static_cast<size_t>(cw + dw) * nu + cu + x]) {
            full = false;
            break;
          }
      for (int y = 0; y < dw; ++y) std::memset(mask + static_cast<size_t>(cw + y) * nu + cu, 0, du);
      addQuad(g, *f, side, cu, cw, du, dw, mesh);
      cu += du - 1;
    }
  }
}

/// The parts concatenated in order, in parallel: each part's first vertex and quad are prefix
/// sums.
QuadMesh concatenate(std::vector<QuadMesh>* parts) {
  std::vector<size_t> first_vertex(parts->size() + 1, 0), first_quad(parts->size() + 1, 0);
  for (size_t n = 0; n < parts->size(); ++n) {
    first_vertex[n + 1] = first_vertex[n] + (*parts)[n].vertices.size();
    first_quad[n + 1] = first_quad[n] + (*parts)[n].quads.size();
  }
  QuadMesh mesh;
  mesh.vertices.resize(first_vertex.back());
  mesh.quads.resize(first_quad.back());
  tbb::parallel_for(size_t{0}, parts->size(), [&](size_t n) {
    QuadMesh& part = (*parts)[n];
    const auto base = static_cast<uint32_t>(first_vertex[n]);
    std::copy(part.vertices.begin(), part.vertices.end(), mesh.vertices.begin() + first_vertex[n]);
    for (size_t q = 0; q < part.quads.size(); ++q) {
      const auto& f = part.quads[q];
      mesh.quads[first_quad[n] + q] = {base + f[0], base + f[1], base + f[2], base + f[3]};
    }
    QuadMesh().vertices.swap(part.vertices);
  });
  return mesh;
}

}  // namespace

QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes,
                      const std::vector<VoxelBox>& regions) {
  const auto& g = map.grid();
  const std::optional<VoxelBox> u = regionsBounds(g, regions);
  if (!u) return {};
  BlockFlags bf(*u);
  fillBlockFlags(map, unknown_occludes, regions, &bf);
  // Planes of every axis are independent: extract and merge each in parallel, then concatenate.
  std::vector<std::array<int, 2>> planes;
  for (int a = 0; a < 3; ++a)
    for (int p = u->lo[a]; p <= u->hi[a]; ++p) planes.push_back({a, p});
  std::vector<QuadMesh> parts(planes.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t n) {
    PlaneFaces f = planeFaces(bf, planes[n][0], planes[n][1]);
    for (int side = 0; side < 2; ++side)
      if (f.any[side]) mergeFaces(g, &f, side, &parts[n]);
  });
  return concatenate(&parts);
}

}  // namespace vantage
