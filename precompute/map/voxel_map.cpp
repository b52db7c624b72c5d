#include "vantage/precompute/voxel_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <functional>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/memory.h"

namespace vantage {

namespace {

/// Node classes of OctoMap's binary format (two bits per child).
constexpr uint8_t kUnknownNode = 0, kOccupiedNode = 1, kFreeNode = 2, kMixedNode = 3;

/// Writes the OcTree of a dense grid in OctoMap's binary node format (OccupancyOcTreeBase::
/// writeBinaryNode: per node two bytes, two bits per child — 00 unknown, 01 occupied leaf, 10 free
/// leaf, 11 inner — then the inner children, depth first). `key0` is the OcTree key of voxel
/// (0, 0, 0); `state(index)` gives each voxel's class.
template <typename State>
void writeBinaryTree(const kernels::GridGeometry& g, const std::array<uint32_t, 3>& key0,
                     State&& state, std::ostream& out) {
  constexpr int kLevels = 16;  // OcTree depth: level 0 = voxels, level 16 = the root
  struct Level {
    uint32_t lo[3], n[3];
    std::vector<uint8_t> cls;
    uint8_t at(uint32_t x, uint32_t y, uint32_t z) const {
      if (x < lo[0] || y < lo[1] || z < lo[2]) return kUnknownNode;
      x -= lo[0], y -= lo[1], z -= lo[2];
      if (x >= n[0] || y >= n[1] || z >= n[2]) return kUnknownNode;
      return cls[(static_cast<size_t>(z) * n[1] + y) * n[0] + x];
    }
  };
  std::vector<Level> levels(kLevels + 1);
  for (int L = 0; L <= kLevels; ++L) {
    Level& lv = levels[L];
    for (int a = 0; a < 3; ++a) {
      lv.lo[a] = key0[a] >> L;
      lv.n[a] = ((key0[a] + static_cast<uint32_t>(g.size[a]) - 1) >> L) - lv.lo[a] + 1;
    }
    lv.cls.assign(static_cast<size_t>(lv.n[0]) * lv.n[1] * lv.n[2], kUnknownNode);
    for (uint32_t z = 0; z < lv.n[2]; ++z)
      for (uint32_t y = 0; y < lv.n[1]; ++y)
        for (uint32_t x = 0; x < lv.n[0]; ++x) {
          uint8_t c;
          if (L == 0) {
            c = state(
                g.index(static_cast<int32_t>(x), static_cast<int32_t>(y), static_cast<int32_t>(z)));
          } else {
            // Uniform leaf children merge into a leaf (OctoMap's pruning); else mixed or unknown.
            const Level& below = levels[L - 1];
            const uint32_t bx = 2 * (lv.lo[0] + x), by = 2 * (lv.lo[1] + y),
                           bz = 2 * (lv.lo[2] + z);
            const uint8_t first = below.at(bx, by, bz);
            bool uniform = first != kMixedNode;
            bool any = first != kUnknownNode;
            for (uint32_t ch = 1; ch < 8; ++ch) {
              const uint8_t cc = below.at(bx + (ch & 1), by + ((ch >> 1) & 1), bz + (ch >> 2));
              uniform = uniform && cc == first;
              any = any || cc != kUnknownNode;
            }
            c = !any ? kUnknownNode : (uniform ? first : kMixedNode);
          }
          lv.cls[(static_cast<size_t>(z) * lv.n[1] + y) * lv.n[0] + x] = c;
        }
  }
  // Pre-order: a node's two bytes, then its inner children.
  std::function<void(int, uint32_t, uint32_t, uint32_t)> node = [&](int L, uint32_t x, uint32_t y,
                                                                    uint32_t z) {
    const Level& below = levels[L - 1];
    uint8_t child_cls[8];
    unsigned char bytes[2] = {0, 0};
    for (int ch = 0; ch < 8; ++ch) {
      child_cls[ch] = below.at(2 * x + (ch & 1), 2 * y + ((ch >> 1) & 1), 2 * z + (ch >> 2));
      // Bit 2i of the byte is set for free and inner children, bit 2i+1 for occupied and inner.
      const uint8_t c = child_cls[ch];
      const int i = ch & 3;
      if (c == kFreeNode || c == kMixedNode)
        bytes[ch >> 2] |= static_cast<unsigned char>(1u << (2 * i));
      if (c == kOccupiedNode || c == kMixedNode)
        bytes[ch >> 2] |= static_cast<unsigned char>(1u << (2 * i + 1));
    }
    out.write(reinterpret_cast<const char*>(bytes), 2);
    for (int ch = 0; ch < 8; ++ch)
      if (child_cls[ch] == kMixedNode)
        node(L - 1, 2 * x + (ch & 1), 2 * y + ((ch >> 1) & 1), 2 * z + (ch >> 2));
  };
  if (levels[kLevels].cls[0] == kMixedNode) node(kLevels, 0, 0, 0);
}

}  // namespace

VoxelMap::VoxelMap(const kernels::GridGeometry& grid) : grid_(grid) {
  const size_t words = static_cast<size_t>((grid.voxelCount() + 63) / 64);
  occ_.assign(words, 0);
  free_.assign(words, 0);
}

VoxelMap VoxelMap::fromOcTree(const octomap::OcTree& tree, int margin_voxels) {
  const double res = tree.getResolution();
  const unsigned depth = tree.getTreeDepth();
  // Key bounds of the known leaves.
  uint32_t lo[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi[3] = {0, 0, 0};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const uint32_t span = 1u << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();  // the leaf's lowest key
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<uint32_t>(lo[a], k[a]);
      hi[a] = std::max<uint32_t>(hi[a], k[a] + span - 1);
    }
  }
  if (lo[0] > hi[0]) throw Error("the map has no known voxels");
  kernels::GridGeometry g;
  g.resolution_m = res;
  const uint32_t half = 1u << (depth - 1);  // key of coordinate 0
  for (int a = 0; a < 3; ++a) {
    const int64_t k0 = static_cast<int64_t>(lo[a]) - margin_voxels;
    g.origin_m[a] = static_cast<double>(k0 - half) * res;
    g.size[a] = static_cast<int32_t>(hi[a] - lo[a] + 1 + 2 * margin_voxels);
  }
  std::ostringstream what;
  what << "the map's dense grid (" << g.size[0] << " x " << g.size[1] << " x " << g.size[2]
       << " voxels of " << res << " m between its known voxels)";
  const double voxels = static_cast<double>(g.size[0]) * g.size[1] * g.size[2];
  if (voxels > kMaxDenseVoxels)
    throw Error(what.str() + " holds " + std::to_string(static_cast<int64_t>(voxels / 1e6)) +
                " M voxels, more than the " +
                std::to_string(static_cast<int64_t>(kMaxDenseVoxels / 1e6)) +
                " M a bake handles; the map spans more space than its content needs (stray "
                "voxels far from the rest?): crop it, or re-map at a coarser resolution");
  // Two bits a voxel here; the bake's bit grids and per-voxel passes take about a byte more.
  checkMemory(static_cast<double>(g.size[0]) * g.size[1] * g.size[2] * 1.25, what.str(),
              "the map spans more space than its content needs (stray voxels far from the rest?); "
              "crop it, or re-map at a coarser resolution");
  VoxelMap m(g);
  const int64_t base[3] = {static_cast<int64_t>(lo[0]) - margin_voxels,
                           static_cast<int64_t>(lo[1]) - margin_voxels,
                           static_cast<int64_t>(lo[2]) - margin_voxels};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const uint32_t span = 1u << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();
    const bool occ = tree.isNodeOccupied(*it);
    auto& bits = occ ? m.occ_ : m.free_;
    const int32_t i0 = static_cast<int32_t>(k[0] - base[0]),
                  j0 = static_cast<int32_t>(k[1] - base[1]),
                  z0 = static_cast<int32_t>(k[2] - base[2]);
    for (uint32_t dz = 0; dz < span; ++dz)
      for (uint32_t dy = 0; dy < span; ++dy)
        for (uint32_t dx = 0; dx < span; ++dx) {
          const int64_t idx = g.index(i0 + static_cast<int32_t>(dx), j0 + static_cast<int32_t>(dy),
                                      z0 + static_cast<int32_t>(dz));
          bits[static_cast<size_t>(idx >> 6)] |= uint64_t{1} << (idx & 63);
        }
  }
  return m;
}

VoxelMap::State VoxelMap::stateAt(double x, double y, double z) const {
  const int32_t i = grid_.cellOf(0, x), j = grid_.cellOf(1, y), k = grid_.cellOf(2, z);
  if (!grid_.contains(i, j, k)) return State::kUnknown;
  return state(grid_.index(i, j, k));
}

std::unique_ptr<octomap::OcTree> VoxelMap::toOcTree() const {
  auto tree = std::make_unique<octomap::OcTree>(grid_.resolution_m);
  const octomap::OcTreeKey k0 =
      tree->coordToKey(grid_.centreOf(0, 0), grid_.centreOf(1, 0), grid_.centreOf(2, 0));
  std::stringstream stream;
  writeBinaryTree(
      grid_, {k0[0], k0[1], k0[2]},
      [&](int64_t idx) -> uint8_t {
        return occupied(idx) ? kOccupiedNode : (free(idx) ? kFreeNode : kUnknownNode);
      },
      stream);
  tree->readBinaryData(stream);
  if (!stream) throw Error("internal error: the OcTree stream could not be read back");
  return tree;
}

}  // namespace vantage
