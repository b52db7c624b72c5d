// One suite over every visibility backend present (Open3D's PermuteDevices): hand-built scenes
// whose answer is plain geometry, agreement with the reference (OctoMap castRay) on the built-in
// worlds, and, for the dense backends, tiled bakes equal to untiled ones. The cuda cases run where
// a GPU is and are skipped, visibly, everywhere else.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <iostream>

#include "bake_fixtures.h"
#include "vantage/core/error.h"
#include "vantage/densebake/lockstep_walk.h"
#include "vantage/densebake/problem.h"
#include "vantage/precompute/shard.h"
#include "vantage/precompute/world.h"

namespace vantage {
namespace {

class OnBackend : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string why;
    if (GetParam() == "cuda" && !densebake::cudaAvailable(&why))
      GTEST_SKIP() << "cuda backend not run here: " << why;
  }
  BakeOptions options() const {
    BakeOptions o;
    o.backend = parseBackend(GetParam());
    return o;
  }
};

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

TEST_P(OnBackend, HandBuiltTableHalfHiddenByAWall) {
  HandMap h;
  h.box(2.0, 3.0, 1.0, 2.0, 0.70, 0.75);  // table top, top face at 0.75 m
  h.box(1.5, 1.55, 1.5, 2.5, 0.0, 2.0);   // wall hiding the table's y > 1.5 half
  BakeOptions opt = options();
  const ContainerResult c = extractContainers(h.map, tableSemantics(), opt);
  ASSERT_EQ(c.containers.size(), 1u);
  EXPECT_EQ(c.targets.points.size(), 400u);  // 20 × 20 cells
  EXPECT_NEAR(c.total_area_m2, 1.0, 1e-9);
  EXPECT_NEAR(c.containers[0].height_m, 0.75, 1e-9);

  // Expected by hand: from (0.5, 1.5, 1.0 m) looking along +x, pitched 20° down, every table
  // cell is inside the frustum (bearing ≤ 18.5° < 31.4°, depression 5.7–9.5° within 20 ± 24.6°,
  // depth 1.5–2.5 m); the wall blocks exactly the cells with y > 1.5. Frustum rechecked here
  // with Eigen rotations, independent of the kernel.
  const Eigen::Vector3d cam(0.5, 1.5, 1.0);
  const Eigen::Matrix3d R_W_C =
      (Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix() *
      (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // optical → body axes
  std::set<int32_t> expected;
  for (size_t t = 0; t < c.targets.points.size(); ++t) {
    const auto& p = c.targets.points[t];
    const Eigen::Vector3d pc = R_W_C.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - cam);
    const double u = 525 * pc.x() / pc.z() + 319.5, v = 525 * pc.y() / pc.z() + 239.5;
    ASSERT_TRUE(pc.z() > 0.5 && pc.z() < 4 && u >= -0.5 && u < 639.5 && v >= -0.5 && v < 479.5);
    if (p[1] < 1.5) expected.insert(static_cast<int32_t>(t));
  }
  ASSERT_EQ(expected.size(), 200u);
  const Viewpoints vp = oneViewpoint(0.5, 1.5, 0.0);
  EXPECT_EQ(row(computeVisibility(h.map, c.targets, vp, opt), 0), expected);
  opt.unknown_occludes = false;  // the room has no unknown space: the same answer
  EXPECT_EQ(row(computeVisibility(h.map, c.targets, vp, opt), 0), expected);
}

TEST_P(OnBackend, UnknownSpaceOccludesUnlessConfiguredFree) {
  if (GetParam() == "embree-pixel")
    GTEST_SKIP() << "embree-pixel: unknown space is tested with the others";
  HandMap h;
  h.box(2.0, 3.0, 1.0, 2.0, 0.70, 0.75);
  // Rebuild with an unknown slab (neither free nor occupied) at x ∈ [1.5, 1.55) over the half y
  // > 1.5.
  VoxelMap m(h.g);
  const auto& g = h.g;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int64_t idx = g.index(i, j, k);
        if (h.map.occupied(idx))
          m.setOccupied(idx);
        else if (!(i == 30 && g.centreOf(1, j) > 1.5))
          m.setFree(idx);
      }
  BakeOptions opt = options();
  const ContainerResult c = extractContainers(m, tableSemantics(), opt);
  const Viewpoints vp = oneViewpoint(0.5, 1.5, 0.0);
  opt.unknown_occludes = true;
  EXPECT_EQ(row(computeVisibility(m, c.targets, vp, opt), 0).size(), 200u);
  opt.unknown_occludes = false;
  EXPECT_EQ(row(computeVisibility(m, c.targets, vp, opt), 0).size(), 400u);
}

INSTANTIATE_TEST_SUITE_P(Backends, OnBackend,
                         ::testing::Values("embree", "reference", "embree-pixel", "cpu-dda",
                                           "cuda"),
                         paramName);

// The occlusion backends against the reference on a sample of positions of every built-in world.
// Classes of disagreement (docs/bake.md, "Where the backends disagree"): rays grazing a voxel edge
// or corner, where Embree's single-precision faces, OctoMap's key walk and the DDA's
// double-precision boundaries can pick either side, a few hundred of 10⁵–10⁶ pairs.
class VersusReference : public OnBackend {};

TEST_P(VersusReference, AgreesOnBuiltInWorlds) {
  for (const char* name : agreementWorlds()) {
    SCOPED_TRACE(name);
    const WorldCase& w = worldCase(name);
    BakeOptions ref = options();
    ref.backend = Backend::kReference;
    const CsrPattern expected =
        computeVisibility(w.map, w.c.targets, w.vps, ref, nullptr, {&w.sample});
    VisibilityStats st;
    const CsrPattern got =
        computeVisibility(w.map, w.c.targets, w.vps, options(), &st, {&w.sample});
    int64_t only_got = 0, only_ref = 0;
    const double j = jaccard(got, expected, &only_got, &only_ref);
    std::cout << name << ": " << GetParam() << " vs reference Jaccard " << j << " on "
              << w.sample.size() << " positions (" << got.nnz() << " vs " << expected.nnz()
              << " pairs; only " << GetParam() << " " << only_got << ", only reference " << only_ref
              << "; " << st.rays << " rays on " << st.device << ")\n";
    EXPECT_GE(j, 0.995);
    if (GetParam() == "cuda") {  // the same kernels, compiled twice: the same V
      BakeOptions cpu = options();
      cpu.backend = Backend::kCpuDda;
      const CsrPattern on_cpu =
          computeVisibility(w.map, w.c.targets, w.vps, cpu, nullptr, {&w.sample});
      EXPECT_EQ(got.indptr, on_cpu.indptr);
      EXPECT_EQ(got.indices, on_cpu.indices);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, VersusReference, ::testing::Values("embree", "cpu-dda", "cuda"),
                         paramName);

// The dense backends bake a map in tiles when it does not fit the memory budget: the same V.
class Tiled : public OnBackend {};

TEST_P(Tiled, TilesGiveTheSameV) {
  const WorldCase& w = worldCase("library");  // the largest built-in world (30 × 20 m)
  BakeOptions opt = options();
  std::vector<int64_t> every5th;
  for (int64_t p = 0; p < static_cast<int64_t>(w.vps.positions.size()); p += 5)
    every5th.push_back(p);
  VisibilityStats one, many;
  const CsrPattern whole = computeVisibility(w.map, w.c.targets, w.vps, opt, &one, {&every5th});
  opt.device_memory_mb = 2;
  const CsrPattern tiled = computeVisibility(w.map, w.c.targets, w.vps, opt, &many, {&every5th});
  std::cout << GetParam() << ": " << one.tiles << " tile(s) unlimited, " << many.tiles
            << " tiles in 2 MiB\n";
  EXPECT_EQ(one.tiles, 1);
  EXPECT_GT(many.tiles, 4);
  EXPECT_EQ(tiled.indptr, whole.indptr);
  EXPECT_EQ(tiled.indices, whole.indices);
  // The walks plus the segments skipped as clear: the table and its sample differ per tile.
  EXPECT_EQ(many.rays + many.rays_skipped, one.rays + one.rays_skipped);
  opt.device_memory_mb = 0.01;  // less than one position needs
  try {
    computeVisibility(w.map, w.c.targets, w.vps, opt, nullptr, {&every5th});
    ADD_FAILURE() << "a budget below one position's needs must be refused";
  } catch (const Error& e) {
    // The library names the option field; the command line says --device-memory-mb (test_cli).
    EXPECT_NE(std::string(e.what()).find("raise device_memory_mb"), std::string::npos) << e.what();
    EXPECT_EQ(e.options(), std::vector<std::string>{"device_memory_mb"});
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Tiled, ::testing::Values("cpu-dda", "cuda"), paramName);

// cpu-dda's batched count pass (runs culled by the frustum planes, the walks in AVX-512 or AVX2
// lanes, the segments FreeSpace finds clear not walked) gives the per-pair pass's V (one pair at
// a time, as a GPU thread), byte for byte, on every built-in world, whole and in tiles of 2 MiB
// (the tiles' crops of the grid), with the skipping and without it; the skipped segments are
// walks the per-pair pass casts. (On these samples of positions the tiles have too few pairs to
// build a table for; the next test has enough.)
TEST(CpuPass, BatchedGivesThePerPairVOnBuiltInWorlds) {
  if (!densebake::lockstepAvailable())
    std::cout << "this CPU has neither AVX-512 nor AVX2 (or VANTAGE_DDA_LOCKSTEP=0): the batched "
                 "pass walks one segment at a time; the run cull is still checked\n";
  int64_t skipped = 0;
  for (const char* name : kBuiltInWorlds) {
    SCOPED_TRACE(name);
    const WorldCase& w = worldCase(name);
    BakeOptions opt;
    opt.backend = Backend::kCpuDda;
    const densebake::Problem p = denseProblem(w.map, w.c.targets, w.vps, opt, w.sample);
    for (const size_t budget : {size_t{0}, size_t{2} << 20}) {
      densebake::RunOptions per_pair, batched, walk_all;
      per_pair.cpu_pass = densebake::CpuPass::kPerPair;
      walk_all.skip_free_space = false;
      per_pair.memory_budget_bytes = batched.memory_budget_bytes = walk_all.memory_budget_bytes =
          budget;
      densebake::RunStats s1, s2, s3;
      const CsrPattern a = densebake::computeVisibility(p, per_pair, &s1);
      const CsrPattern b = densebake::computeVisibility(p, batched, &s2);
      const CsrPattern c = densebake::computeVisibility(p, walk_all, &s3);
      EXPECT_EQ(a.indptr, b.indptr);
      EXPECT_EQ(a.indices, b.indices);
      EXPECT_EQ(a.indptr, c.indptr);
      EXPECT_EQ(a.indices, c.indices);
      EXPECT_EQ(s1.rays, s2.rays + s2.skipped);
      EXPECT_EQ(s1.rays, s3.rays);
      EXPECT_EQ(s3.skipped, 0);
      EXPECT_EQ(s1.skipped, 0);
      EXPECT_GT(a.nnz(), 1000);
      skipped += s2.skipped;
      std::cout << name << ": " << s1.rays << " walks (" << s2.skipped << " skipped by the batched "
                << "pass), " << a.nnz() << " pairs, " << s2.tiles << " tile(s), per pair "
                << s1.kernel_seconds << " s, batched " << s2.kernel_seconds << " s, walking all "
                << s3.kernel_seconds << " s\n";
    }
  }
  std::cout << skipped << " segments skipped over the samples\n";
}

// With every third position (enough pairs for the table to pay), the office and the apartment
// have clear runs and segments: the batched pass skips their walks and gives the V of walking
// every segment, byte for byte.
TEST(CpuPass, SkippingFreeSpaceGivesTheVOfWalkingEverySegment) {
  for (const char* name : {"office", "apartment"}) {
    SCOPED_TRACE(name);
    const WorldCase& w = worldCase(name);
    BakeOptions opt;
    opt.backend = Backend::kCpuDda;
    std::vector<int64_t> positions;
    for (int64_t q = 0; q < static_cast<int64_t>(w.vps.positions.size()); q += 3)
      positions.push_back(q);
    const densebake::Problem p = denseProblem(w.map, w.c.targets, w.vps, opt, positions);
    densebake::RunOptions skip, walk_all;
    walk_all.skip_free_space = false;
    densebake::RunStats s1, s2;
    const CsrPattern a = densebake::computeVisibility(p, walk_all, &s1);
    const CsrPattern b = densebake::computeVisibility(p, skip, &s2);
    EXPECT_EQ(a.indptr, b.indptr);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(s1.rays, s2.rays + s2.skipped);
    EXPECT_GT(s2.skipped, s1.rays / 10);
    std::cout << name << ": " << s1.rays << " walks, " << s2.skipped << " of them skipped; "
              << a.nnz() << " pairs seen; walking all " << s1.kernel_seconds << " s, skipping "
              << s2.kernel_seconds << " s\n";
  }
}

// A bake sharded over ranks (bake --mpi): each rank's rows, computed for its run of positions
// alone and merged, are the single process's V; the runs share the estimated cost.
class Sharded : public OnBackend {};

TEST_P(Sharded, RanksRowsMergeIntoTheSingleProcessV) {
  const WorldCase& w = worldCase("office");
  const BakeOptions opt = options();
  const CsrPattern whole = computeVisibility(w.map, w.c.targets, w.vps, opt);
  const double reach = kernels::maxSeeingDistance(opt.camera);
  for (const int ranks : {1, 2, 3}) {
    const ShardPlan plan = planShards(w.vps, w.c.targets, reach, ranks);
    ASSERT_EQ(plan.chunks(), 8 * ranks);
    EXPECT_EQ(plan.bounds.front(), 0);
    EXPECT_EQ(plan.bounds.back(), static_cast<int64_t>(w.vps.positions.size()));
    EXPECT_TRUE(std::is_sorted(plan.bounds.begin(), plan.bounds.end()));
    std::vector<ShardRows> parts;
    int64_t rays = 0, most = 0;
    for (int r = 0; r < ranks; ++r) {
      const std::vector<int64_t> mine = plan.positions(r);
      VisibilityStats st;
      const CsrPattern local = computeVisibility(w.map, w.c.targets, w.vps, opt, &st, {&mine});
      parts.push_back(shardRows(local, plan, r));
      EXPECT_EQ(parts.back().indices.size(), static_cast<size_t>(local.nnz()));  // all its own
      rays += st.rays;
      most = std::max(most, st.rays);
    }
    const CsrPattern merged = mergeShards(parts, plan, whole.rows, whole.cols);
    EXPECT_EQ(merged.indptr, whole.indptr) << ranks << " ranks";
    EXPECT_EQ(merged.indices, whole.indices) << ranks << " ranks";
    // The busiest rank casts at most 1.3 times its fair share of the rays.
    std::cout << GetParam() << ", " << ranks << " ranks: the busiest casts " << most << " of "
              << rays << " rays\n";
    EXPECT_LE(static_cast<double>(most), 1.3 * static_cast<double>(rays) / ranks);
    if (ranks == 3) {
      // Parts swapped, or naming a cell past the targets: refused, not merged.
      std::vector<ShardRows> swapped = {parts[1], parts[0], parts[2]};
      if (swapped[0].rowCount() != swapped[1].rowCount()) {
        EXPECT_THROW(mergeShards(swapped, plan, whole.rows, whole.cols), Error);
      }
      std::vector<ShardRows> bad = parts;
      ASSERT_FALSE(bad[1].indices.empty());
      bad[1].indices[0] = static_cast<int32_t>(whole.cols);
      EXPECT_THROW(mergeShards(bad, plan, whole.rows, whole.cols), Error);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Sharded, ::testing::Values("embree", "cpu-dda", "cuda"),
                         paramName);

/// A shared map's bake problem: the small house mapped from its Gazebo world, or a real OctoMap.
WorldCase sharedCase(const std::string& name) {
  WorldCase w;
  const std::filesystem::path data = test::sharedData();
  if (name == "small_house")
    w.map = VoxelMap::fromOcTree(
        *buildMap(loadWorld(data / "env_small_house/worlds/small_house.world"), MapOptions{}).tree);
  else
    w.map = VoxelMap::fromOcTree(*readOctoMap(data / "octomap" / (name + ".bt")));
  const BakeOptions opt;
  Semantics sem = builtInSemantics();
  w.c = extractContainers(w.map, sem, opt);
  w.vps = makeViewpoints(buildPotentialMap(w.map, w.c, opt), opt);
  return w;
}

// Issue 33: the sharded bake's V is the single process's byte for byte on the shared small house
// and on real OctoMaps too (each rank's scene once held its own positions' faces only, and 85 of
// the small house's rows differed with 2 ranks).
TEST_P(Sharded, RanksGiveTheSingleProcessVOnSharedMaps) {
  VANTAGE_REQUIRE_SHARED_DATA();
  const BakeOptions opt = options();
  const double reach = kernels::maxSeeingDistance(opt.camera);
  for (const char* name : {"small_house", "freiburg1_360", "fr_079"}) {
    const WorldCase w = sharedCase(name);
    const CsrPattern whole = computeVisibility(w.map, w.c.targets, w.vps, opt);
    ASSERT_GT(whole.nnz(), 100000) << name;
    for (const int ranks : {2, 3}) {
      const ShardPlan plan = planShards(w.vps, w.c.targets, reach, ranks);
      std::vector<ShardRows> parts;
      for (int r = 0; r < ranks; ++r) {
        const std::vector<int64_t> mine = plan.positions(r);
        parts.push_back(shardRows(
            computeVisibility(w.map, w.c.targets, w.vps, opt, nullptr, {&mine}), plan, r));
      }
      const CsrPattern merged = mergeShards(parts, plan, whole.rows, whole.cols);
      int64_t differ = 0;
      for (int64_t row = 0; row < whole.rows; ++row)
        differ += !std::equal(whole.indices.begin() + whole.indptr[row],
                              whole.indices.begin() + whole.indptr[row + 1],
                              merged.indices.begin() + merged.indptr[row],
                              merged.indices.begin() + merged.indptr[row + 1]);
      EXPECT_EQ(differ, 0) << name << ", " << ranks << " ranks: rows of V that differ";
      EXPECT_TRUE(merged.indptr == whole.indptr && merged.indices == whole.indices)
          << name << ", " << ranks << " ranks: V is not the single process's byte for byte";
    }
  }
}

}  // namespace
}  // namespace vantage
