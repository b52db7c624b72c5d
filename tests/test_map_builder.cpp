// World → OctoMap on a hand-built room (expected voxels worked out by hand), against OctoMap's own
// insertPointCloud, and across thread counts (every built-in world: test_worlds.cpp).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <tbb/global_control.h>

#include <fstream>
#include <iostream>

#include "map_checks.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"

namespace vantage {
namespace {

using test::State;
using test::stateAt;

double occupiedTop(const octomap::OcTree& tree, double x0, double y0, double x1, double y1) {
  double top = -1e9;
  for (auto it = tree.begin_leafs_bbx(octomap::point3d(x0, y0, -1), octomap::point3d(x1, y1, 4)),
            end = tree.end_leafs_bbx();
       it != end; ++it)
    if (tree.isNodeOccupied(*it)) top = std::max(top, it.getZ() + it.getSize() / 2);
  return top;
}

const World& room() {
  static const World w = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  return w;
}

TEST(MapBuilder, HandBuiltRoomHasTheVoxelsWorkedOutByHand) {
  const MapResult r = buildMap(room(), MapOptions{});
  const octomap::OcTree& t = *r.tree;
  EXPECT_DOUBLE_EQ(t.getResolution(), 0.05);
  // Floor top at z = 0: the layer [-0.05, 0) is occupied, the air above it free.
  EXPECT_EQ(stateAt(t, 2.525, 1.525, -0.025), State::kOccupied);
  EXPECT_EQ(stateAt(t, 2.525, 1.525, 0.025), State::kFree);
  EXPECT_EQ(stateAt(t, 2.0, 1.5, 1.0), State::kFree);
  // Table top 0.70–0.75 m over (1.0, 2.0): occupied, air above free, open space below free.
  EXPECT_EQ(stateAt(t, 1.025, 2.025, 0.725), State::kOccupied);
  EXPECT_EQ(stateAt(t, 1.025, 2.025, 0.775), State::kFree);
  EXPECT_EQ(stateAt(t, 1.025, 2.025, 0.325), State::kFree);
  EXPECT_NEAR(occupiedTop(t, 0.8, 1.9, 1.2, 2.1), 0.75, 1e-6);
  // Inside the closed cabinet (2.7–3.3 × 0.3–0.7 × 0–1 m): never seen.
  EXPECT_EQ(stateAt(t, 3.025, 0.525, 0.525), State::kUnknown);
  EXPECT_EQ(stateAt(t, 3.025, 0.525, 1.0 - 0.025), State::kOccupied);  // its top is seen
  // West wall spans x -0.05..0.05: its inner face voxel [0, 0.05) is occupied, outside unknown.
  EXPECT_EQ(stateAt(t, 0.025, 1.525, 1.025), State::kOccupied);
  EXPECT_EQ(stateAt(t, -0.175, 1.525, 1.025), State::kUnknown);
  EXPECT_EQ(stateAt(t, 4.175, 1.525, 0.525), State::kUnknown);
  // Inside the room's 2 m walls, almost everything up to 2 m is known.
  int known = 0, total = 0;
  for (double x = 0.125; x < 3.9; x += 0.25)
    for (double y = 0.125; y < 2.9; y += 0.25)
      for (double z = 0.125; z < 1.9; z += 0.25) {
        ++total;
        known += stateAt(t, x, y, z) != State::kUnknown;
      }
  EXPECT_GT(known, total * 0.9) << known << " of " << total;
  EXPECT_GT(r.stats.scans, 0);
  EXPECT_EQ(r.stats.scans, r.stats.scan_positions * 3);
}

TEST(MapBuilder, DenseCarvingAgreesWithOctomapInsertPointCloud) {
  MapOptions dense;
  MapOptions baseline = dense;
  baseline.insertion = "octomap";
  const MapResult a = buildMap(room(), dense), b = buildMap(room(), baseline);
  // Compare voxel by voxel over the dense grid.
  const auto& g = a.stats.grid;
  int64_t both_occ = 0, either_occ = 0, both_free = 0, either_free = 0, same = 0, known = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const double x = g.centreOf(0, i), y = g.centreOf(1, j), z = g.centreOf(2, k);
        const State sa = stateAt(*a.tree, x, y, z), sb = stateAt(*b.tree, x, y, z);
        both_occ += sa == State::kOccupied && sb == State::kOccupied;
        either_occ += sa == State::kOccupied || sb == State::kOccupied;
        both_free += sa == State::kFree && sb == State::kFree;
        either_free += sa == State::kFree || sb == State::kFree;
        if (sa != State::kUnknown || sb != State::kUnknown) {
          ++known;
          same += sa == sb;
        }
      }
  const double j_occ = static_cast<double>(both_occ) / either_occ;
  const double j_free = static_cast<double>(both_free) / either_free;
  std::cout << "dense vs insertPointCloud: occupied Jaccard " << j_occ << ", free Jaccard "
            << j_free << ", same state " << static_cast<double>(same) / known << "\n";
  // They differ where OctoMap's log-odds let later rays clear a voxel hit once (grazing rays at
  // wall and table edges); dense carving keeps every hit voxel occupied.
  EXPECT_GE(j_free, 0.995);
  EXPECT_GE(j_occ, 0.99);
}

TEST(MapBuilder, SameMapWithOneOrTwoThreads) {
  std::unique_ptr<octomap::OcTree> one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = buildMap(room(), MapOptions{}).tree;
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = buildMap(room(), MapOptions{}).tree;
  }
  ASSERT_EQ(one->size(), two->size());
  auto a = one->begin_leafs(), b = two->begin_leafs();
  for (; a != one->end_leafs(); ++a, ++b) {
    ASSERT_EQ(a.getKey(), b.getKey());
    ASSERT_EQ(one->isNodeOccupied(*a), two->isNodeOccupied(*b));
  }
}

TEST(MapBuilder, BadOptionsAndStartPosesAreRejected) {
  MapOptions o;
  o.resolution_m = 0;
  EXPECT_THROW(buildMap(room(), o), Error);
  o = MapOptions{};
  o.sensor_heights_m.clear();
  EXPECT_THROW(buildMap(room(), o), Error);
  World w = room();
  w.start_poses["Z"] = Pose2{3.0, 0.5, 0.0};  // inside the cabinet
  try {
    buildMap(w, MapOptions{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("start pose Z"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage
