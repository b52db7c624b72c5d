// Reading the real OctoMaps of shared/data, round trips, and bad files.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {
namespace {

std::string errorOf(const std::filesystem::path& p) {
  try {
    readOctoMap(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct RealMap {
  const char* file;
  double res;
  double min[3], max[3];  // SOURCES.md, rounded
  const char* type;
};

TEST(OctoMapIo, ReadsTheRealFreiburgAndTumMaps) {
  VANTAGE_REQUIRE_SHARED_DATA();
  for (const RealMap& m :
       {RealMap{"geb079.bt", 0.08, {-8, -7.5, -0.3}, {31, 7.4, 2.8}, "OcTree"},
        RealMap{"fr_079.bt", 0.05, {-9.8, -10, -0.4}, {34, 8.2, 2.9}, "OcTree"},
        RealMap{"freiburg1_360.bt", 0.02, {-3.8, -4.7, -0.2}, {3.5, 3.2, 4.3}, "ColorOcTree"}}) {
    std::string type;
    const auto tree = readOctoMap(test::sharedData() / "octomap" / m.file, &type);
    const MapStats s = computeMapStats(*tree);
    EXPECT_EQ(type, m.type) << m.file;
    EXPECT_NEAR(s.resolution_m, m.res, 1e-9) << m.file;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s.min_m[a], m.min[a], 0.3) << m.file << " axis " << a;
      EXPECT_NEAR(s.max_m[a], m.max[a], 0.3) << m.file << " axis " << a;
    }
    EXPECT_GT(s.occupied_voxels, 10000) << m.file;
    EXPECT_GT(s.free_voxels, s.occupied_voxels) << m.file;
    EXPECT_GT(s.unknown_voxels, 0) << m.file;
  }
}

/// Every voxel of `m` against the leaves of `tree`, found by OctoMap's own leaf iterator: each
/// leaf's voxels carry its state, the rest of the grid is unknown, and the grid is the leaves'
/// key bounds plus the margin.
void expectVoxelMapIsTheTree(const octomap::OcTree& tree, const VoxelMap& m, int margin) {
  const unsigned depth = tree.getTreeDepth();
  uint32_t lo[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi[3] = {0, 0, 0};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const uint32_t span = 1u << (depth - it.getDepth());
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<uint32_t>(lo[a], it.getIndexKey()[a]);
      hi[a] = std::max<uint32_t>(hi[a], it.getIndexKey()[a] + span - 1);
    }
  }
  const auto& g = m.grid();
  for (int a = 0; a < 3; ++a)
    ASSERT_EQ(g.size[a], static_cast<int32_t>(hi[a] - lo[a] + 1 + 2 * margin));
  std::vector<uint8_t> want(static_cast<size_t>(g.size[0]) * g.size[1] * g.size[2], 0);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const uint32_t span = 1u << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();
    const uint8_t state = tree.isNodeOccupied(*it) ? 1 : 2;
    for (uint32_t dz = 0; dz < span; ++dz)
      for (uint32_t dy = 0; dy < span; ++dy)
        for (uint32_t dx = 0; dx < span; ++dx)
          want[static_cast<size_t>(g.index(k[0] - lo[0] + margin + dx, k[1] - lo[1] + margin + dy,
                                           k[2] - lo[2] + margin + dz))] = state;
  }
  int64_t known = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(static_cast<int>(m.state(static_cast<int64_t>(i))), static_cast<int>(want[i]))
        << "voxel " << i;
    known += want[i] != 0;
  }
  EXPECT_GT(known, 0);
}

TEST(OctoMapIo, DenseGridHoldsEveryLeafOfTheTree) {
  // Leaves at many depths: random occupied and free voxels, a free block pruned into leaves
  // coarser than the 16-voxel slabs fromOcTree walks in parallel, and a one-voxel-wide column
  // (a grid too thin for the slabs to be filled in parallel).
  octomap::OcTree tree(0.05);
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (int i = 0; i < 20000; ++i)
    tree.updateNode(octomap::point3d(u(rng), u(rng), 0.5f * u(rng)), i % 3 == 0);
  for (int z = 0; z < 64; ++z)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        tree.updateNode(octomap::point3d(3.2f + 0.05f * x + 0.025f, 3.2f + 0.05f * y + 0.025f,
                                         3.2f + 0.05f * z + 0.025f),
                        false);
  tree.updateInnerOccupancy();
  tree.prune();
  unsigned coarsest = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    coarsest = std::min(coarsest, it.getDepth());
  EXPECT_LT(coarsest, tree.getTreeDepth() - 4) << "no leaf wider than a slab";
  for (const int margin : {0, 1, 3})
    expectVoxelMapIsTheTree(tree, VoxelMap::fromOcTree(tree, margin), margin);
  octomap::OcTree column(0.05);
  for (int z = 0; z < 100; ++z)
    column.updateNode(octomap::point3d(0.025f, 0.025f, 0.05f * z + 0.025f), z % 2 == 0);
  expectVoxelMapIsTheTree(column, VoxelMap::fromOcTree(column, 0), 0);
  if (test::haveSharedData()) {
    const auto real = readOctoMap(test::sharedData() / "octomap" / "fr_079.bt");
    expectVoxelMapIsTheTree(*real, VoxelMap::fromOcTree(*real), 1);
  } else
    std::cout << "shared data not found: the real maps are not checked\n";
}

TEST(OctoMapIo, RoundTripKeepsEveryLeaf) {
  octomap::OcTree tree(0.05);
  for (int i = 0; i < 200; ++i) {
    tree.updateNode(octomap::point3d(0.05f * i, 0.1f, 0.2f), true);
    tree.updateNode(octomap::point3d(0.05f * i, -0.4f, 0.2f), false);
  }
  tree.updateInnerOccupancy();
  const auto dir = test::scratchDir();
  for (const char* name : {"m.bt", "m.ot"}) {
    writeOctoMap(tree, dir / name, false);
    const auto back = readOctoMap(dir / name);
    const MapStats a = computeMapStats(tree), b = computeMapStats(*back);
    EXPECT_EQ(a.occupied_voxels, b.occupied_voxels) << name;
    EXPECT_EQ(a.free_voxels, b.free_voxels) << name;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const octomap::OcTreeNode* n = back->search(it.getKey(), it.getDepth());
      ASSERT_NE(n, nullptr);
      EXPECT_EQ(back->isNodeOccupied(n), tree.isNodeOccupied(*it));
    }
  }
  EXPECT_THROW(writeOctoMap(tree, dir / "m.bt", false), Error);  // refuses to overwrite
  EXPECT_NO_THROW(writeOctoMap(tree, dir / "m.bt", true));
  EXPECT_THROW(writeOctoMap(tree, dir / "missing-folder/m.bt", true), Error);
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);  // no temporaries left behind
}

TEST(OctoMapIo, RejectsMissingForeignAndTruncatedFiles) {
  const auto dir = test::scratchDir();
  EXPECT_NE(errorOf(dir / "none.bt").find("does not exist"), std::string::npos);
  test::writeText(dir / "text.bt", "hello, I am a text file\n");
  EXPECT_NE(errorOf(dir / "text.bt").find("not an OctoMap file"), std::string::npos);
  test::writeText(dir / "header.bt", "# Octomap OcTree binary file\nid OcTree\nsize 10\n");
  EXPECT_NE(errorOf(dir / "header.bt").find("header"), std::string::npos);

  octomap::OcTree tree(0.1);
  for (int i = 0; i < 500; ++i)
    tree.updateNode(octomap::point3d(0.1f * i, 0.1f * (i % 7), 0), true);
  tree.writeBinary((dir / "full.bt").string());
  std::ifstream in(dir / "full.bt", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  test::writeText(dir / "cut.bt", bytes.substr(0, bytes.size() * 2 / 3));
  const std::string e = errorOf(dir / "cut.bt");
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("cut.bt"), std::string::npos) << e;
  EXPECT_EQ(errorOf(dir / "full.bt"), "");
}

// Issue 14, class 4: a map of a few hundred bytes whose two voxels lie kilometres apart (or a
// resolution of 1 mm with voxels 60 m apart) asks for a dense grid of billions of voxels; it is
// refused with the grid's size and the fix before anything is allocated.
TEST(OctoMapIo, TwoFarVoxelsAreRefusedBeforeTheDenseGridIsAllocated) {
  const auto dir = test::scratchDir();
  const auto refusal = [](const octomap::OcTree& t) {
    try {
      VoxelMap::fromOcTree(t);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  octomap::OcTree far(0.05);
  far.updateNode(octomap::point3d(0, 0, 0), true);
  far.updateNode(octomap::point3d(1600, 1600, 0), true);  // OctoMap's keys reach ±1638 m here
  far.writeBinary((dir / "far.bt").string());
  EXPECT_LT(std::filesystem::file_size(dir / "far.bt"), 1024u);
  const std::string e = refusal(*readOctoMap(dir / "far.bt"));
  EXPECT_NE(e.find("the map's dense grid (32003 x 32003 x 3 voxels of 0.05 m"), std::string::npos)
      << e;
  EXPECT_NE(e.find("stray voxels far from the rest?"), std::string::npos) << e;
  octomap::OcTree fine(0.001);
  fine.updateNode(octomap::point3d(0, 0, 0), true);
  fine.updateNode(octomap::point3d(30, 30, 30), true);
  EXPECT_NE(refusal(fine).find("voxels of 0.001 m"), std::string::npos);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

TEST(OctoMapIo, GridKeysAreOctomapKeys) {
  octomap::OcTree tree(0.05);
  for (const auto& p : {octomap::point3d(-2.31f, 0.42f, 0.77f),
                        octomap::point3d(1.07f, -3.5f, 0.02f), octomap::point3d(0.0f, 0.0f, 1.9f)})
    tree.updateNode(p, true);
  const VoxelMap map = VoxelMap::fromOcTree(tree);
  const auto& g = map.grid();
  int occupied = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const octomap::OcTreeKey key =
            tree.coordToKey(octomap::point3d(g.centreOf(0, i), g.centreOf(1, j), g.centreOf(2, k)));
        ASSERT_EQ(g.keyOf(0, i), key[0]);
        ASSERT_EQ(g.keyOf(1, j), key[1]);
        ASSERT_EQ(g.keyOf(2, k), key[2]);
        if (map.occupied(g.index(i, j, k))) {
          ++occupied;
          const octomap::OcTreeNode* n = tree.search(key);
          ASSERT_TRUE(n && tree.isNodeOccupied(n));
        }
      }
  EXPECT_EQ(occupied, 3);
}

}  // namespace
}  // namespace vantage
