#include "vantage/precompute/voxel_map.h"

#include <octomap/OcTree.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <functional>
#include <map>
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

namespace {

/// A node of the OcTree with its lowest key and its depth (the root: depth 0, key 0).
struct Subtree {
  const octomap::OcTreeNode* node;
  octomap::OcTreeKey key;
  unsigned depth;
};

/// Calls f(node) for every node at or below `s` that is a leaf, at the tree's full depth, or at
/// `stop` (stop = tree_depth: every leaf, as the tree's leaf iterator visits them; a smaller
/// stop: the subtrees at that depth and the leaves above it, which hold every leaf once).
template <typename F>
void forEachLeaf(const octomap::OcTree& tree, const Subtree& s, unsigned stop, unsigned tree_depth,
                 F& f) {
  if (s.depth == stop || s.depth == tree_depth || !tree.nodeHasChildren(s.node)) {
    f(s);
    return;
  }
  const auto half = static_cast<octomap::key_type>(1u << (tree_depth - s.depth - 1));
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(s.node, i)) continue;
    Subtree c{tree.getNodeChild(s.node, i), s.key, s.depth + 1};
    // OctoMap's child order: bit 0 along x, bit 1 along y, bit 2 along z.
    for (int a = 0; a < 3; ++a)
      if (i & (1u << a)) c.key[a] = static_cast<octomap::key_type>(c.key[a] + half);
    forEachLeaf(tree, c, stop, tree_depth, f);
  }
}

/// Sets bits [first, first + count) of `bits` (plain, not atomic: one thread per word range).
void setBitRange(std::vector<uint64_t>& bits, int64_t first, int64_t count) {
  while (count > 0) {
    const int64_t w = first >> 6, b = first & 63;
    const int64_t n = std::min<int64_t>(count, 64 - b);
    const uint64_t mask = (n == 64 ? ~uint64_t{0} : ((uint64_t{1} << n) - 1)) << b;
    bits[static_cast<size_t>(w)] |= mask;
    first += n;
    count -= n;
  }
}

}  // namespace

namespace {

/// Key bounds of the known leaves of the subtrees (lo > hi when there are none).
void knownKeyBounds(const octomap::OcTree& tree, const std::vector<Subtree>& parts, unsigned depth,
                    uint32_t lo[3], uint32_t hi[3]) {
  struct Bounds {
    uint32_t lo[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi[3] = {0, 0, 0};
  };
  tbb::combinable<Bounds> part_bounds;
  tbb::parallel_for(size_t{0}, parts.size(), [&](size_t n) {
    Bounds& b = part_bounds.local();
    auto grow = [&](const Subtree& leaf) {
      const uint32_t span = 1u << (depth - leaf.depth);
      for (int a = 0; a < 3; ++a) {
        b.lo[a] = std::min<uint32_t>(b.lo[a], leaf.key[a]);
        b.hi[a] = std::max<uint32_t>(b.hi[a], leaf.key[a] + span - 1);
      }
    };
    forEachLeaf(tree, parts[n], depth, depth, grow);
  });
  for (int a = 0; a < 3; ++a) {
    lo[a] = UINT32_MAX;
    hi[a] = 0;
  }
  part_bounds.combine_each([&](const Bounds& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  });
}

/// The dense grid over the key bounds and a margin, refused when no bake could hold it.
kernels::GridGeometry denseGridOf(const uint32_t lo[3], const uint32_t hi[3], double res,
                                  unsigned depth, int margin_voxels) {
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
  return g;
}

}  // namespace

VoxelMap VoxelMap::fromOcTree(const octomap::OcTree& tree, int margin_voxels) {
  const double res = tree.getResolution();
  const unsigned depth = tree.getTreeDepth();
  // The tree cut into subtrees 16 voxels wide (and the coarser leaves above them), walked in
  // parallel: the leaf iterator alone took most of this function's time on a real map.
  constexpr unsigned kSlabLevels = 4;  // subtrees of 2^4 voxels per axis
  const unsigned cut = depth > kSlabLevels ? depth - kSlabLevels : 0;
  std::vector<Subtree> parts;
  auto keep = [&](const Subtree& part) { parts.push_back(part); };
  if (tree.getRoot()) forEachLeaf(tree, Subtree{tree.getRoot(), {0, 0, 0}, 0}, cut, depth, keep);
  uint32_t lo[3], hi[3];
  knownKeyBounds(tree, parts, depth, lo, hi);
  if (lo[0] > hi[0]) throw Error("the map has no known voxels");
  const kernels::GridGeometry g = denseGridOf(lo, hi, res, depth, margin_voxels);
  VoxelMap m(g);
  const int64_t base[3] = {static_cast<int64_t>(lo[0]) - margin_voxels,
                           static_cast<int64_t>(lo[1]) - margin_voxels,
                           static_cast<int64_t>(lo[2]) - margin_voxels};
  // Each leaf's voxels, a row of `span` bits at a time.
  auto fill = [&](const Subtree& leaf) {
    const uint32_t span = 1u << (depth - leaf.depth);
    auto& bits = tree.isNodeOccupied(leaf.node) ? m.occ_ : m.free_;
    const auto i0 = static_cast<int32_t>(leaf.key[0] - base[0]),
               j0 = static_cast<int32_t>(leaf.key[1] - base[1]),
               z0 = static_cast<int32_t>(leaf.key[2] - base[2]);
    for (uint32_t dz = 0; dz < span; ++dz)
      for (uint32_t dy = 0; dy < span; ++dy)
        setBitRange(bits, g.index(i0, j0 + static_cast<int32_t>(dy), z0 + static_cast<int32_t>(dz)),
                    span);
  };
  // The subtrees by the 16 voxel layers they cover: layers of one slab lie in one stretch of
  // the bit arrays, next to their neighbour slabs' only at its two ends. The even slabs run in
  // parallel, then the odd ones, so no two threads write one word; the coarser leaves (wider
  // than a slab) run last, alone.
  std::map<int64_t, std::vector<size_t>> slabs;
  std::vector<size_t> coarse;
  for (size_t n = 0; n < parts.size(); ++n) {
    if (parts[n].depth < cut)
      coarse.push_back(n);
    else
      slabs[parts[n].key[2] >> kSlabLevels].push_back(n);
  }
  std::vector<const std::vector<size_t>*> phase[2];
  for (const auto& [slab, members] : slabs) phase[slab & 1].push_back(&members);
  // Slabs two apart are a slab (16 layers of nx · ny bits) apart: no shared word once a layer
  // holds 4 voxels. Thinner grids are filled by one thread.
  const bool apart = static_cast<int64_t>(g.size[0]) * g.size[1] >= 4;
  for (const auto& ph : phase) {
    auto run = [&](size_t s) {
      for (size_t n : *ph[s]) forEachLeaf(tree, parts[n], depth, depth, fill);
    };
    if (apart)
      tbb::parallel_for(size_t{0}, ph.size(), run);
    else
      for (size_t s = 0; s < ph.size(); ++s) run(s);
  }
  for (size_t n : coarse) forEachLeaf(tree, parts[n], depth, depth, fill);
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
