// The runtime against independent truth: travel times on hand-built grids, the score formula by
// hand, incremental NewA against a full CHOLMOD recompute, and each policy's choice where the
// right answer is obvious. Bundles are built by hand here (the runtime reads only files).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "test_support.h"
#include "vantage/core/bundle_format.h"
#include "vantage/core/error.h"
#include "vantage/core/map_server.h"
#include "vantage/core/npy.h"
#include "vantage/core/sparse.h"
#include "vantage/runtime/search.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

/// A hand-made bundle: a W × H viewpoint grid (stride 1 m) with blocked cells, one orientation
/// (yaw 0) unless told, the given rows of V over `cells` container cells.
struct HandBundle {
  int W, H, O = 1;
  std::vector<std::string> rows;  ///< grid, top row first: '.' navigable, '#' blocked
  int64_t cells = 0;
  std::vector<std::vector<int32_t>> v;  ///< per viewpoint (position-major), the cells it sees

  fs::path write(const fs::path& dir) const {
    fs::create_directories(dir);
    std::vector<float> vp, tg;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (rows[H - 1 - y][x] != '.') continue;
        for (int o = 0; o < O; ++o) {
          vp.push_back(x + 0.5f);
          vp.push_back(y + 0.5f);
          vp.push_back(static_cast<float>(2 * M_PI * o / O));
        }
      }
    for (int64_t c = 0; c < cells; ++c) {
      tg.insert(tg.end(), {100.0f + c, 100.0f, 0.75f, 1.0f});
    }
    const int64_t n = static_cast<int64_t>(vp.size() / 3);
    CsrPattern V;
    V.rows = n;
    V.cols = cells;
    V.indptr.push_back(0);
    for (int64_t r = 0; r < n; ++r) {
      if (r < static_cast<int64_t>(v.size()))
        V.indices.insert(V.indices.end(), v[r].begin(), v[r].end());
      V.indptr.push_back(static_cast<int64_t>(V.indices.size()));
    }
    const CsrPattern Vt = transposePattern(V);
    writeNpy(dir / "viewpoints.npy", {n, 3}, vp);
    writeNpy(dir / "targets.npy", {cells, 4}, tg);
    writeNpy(dir / "visibility_indptr.npy", {n + 1}, V.indptr);
    writeNpy(dir / "visibility_indices.npy", {static_cast<int64_t>(V.indices.size())}, V.indices);
    writeNpy(dir / "visibility_t_indptr.npy", {cells + 1}, Vt.indptr);
    writeNpy(dir / "visibility_t_indices.npy", {static_cast<int64_t>(Vt.indices.size())},
             Vt.indices);
    writeMapServerPair(dir / "potential.yaml", "potential.pgm", W, H,
                       std::vector<uint8_t>(W * H, 254), 1.0, 0, 0);
    // The manifest through the format module, as the bake writes it.
    bundle::Manifest m;
    m.provenance.map = {"hand", "x"};
    m.map_resolution_m = 0.05;
    m.options_json = R"({"camera":{"width_px":640,"height_px":480,"fx_px":525.0,"fy_px":525.0,
        "cx_px":319.5,"cy_px":239.5,"min_range_m":0.5,"max_range_m":4.0},
        "camera_height_m":1.0,"camera_pitch_down_deg":20.0,"tilts_deg":[0.0]})";
    m.sizes.positions = n / O;
    m.sizes.orientations = O;
    m.sizes.viewpoints = n;
    m.sizes.targets = cells;
    m.sizes.visibility_nnz = V.nnz();
    m.sizes.total_area_m2 = cells * 0.0025;
    m.sizes.viewpoint_grid = {W, H, 1.0, 0.0, 0.0};
    m.sizes.potential_map = {W, H, 1.0, 0.0, 0.0};
    std::ofstream(dir / bundle::files::kManifest) << bundle::toJson(m);
    return dir;
  }
};

TEST(Travel, StraightDiagonalAndAroundAWall) {
  HandBundle h{7, 5, 1, {".......", "...#...", "...#...", "...#...", "......."}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const TravelTimes t = travelTimes(b, Pose2{0.5, 2.5, 0});
  auto dist = [&](int x, int y) { return t.distance_m[y * 7 + x]; };
  EXPECT_DOUBLE_EQ(dist(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(dist(2, 2), 2.0);                   // straight
  EXPECT_NEAR(dist(2, 4), 2 * std::sqrt(2.0), 1e-12);  // diagonal
  // Around the wall at x = 3 (rows 1-3), over its end at (3, 4); no corner cutting, so the step
  // (3,4)→(4,3) is not allowed (it would graze the wall's corner (3,3)):
  // (0,2)→(2,4) 2√2, →(3,4) 1, →(4,4) 1, →(4,2) 2 = 2√2 + 4.
  EXPECT_NEAR(dist(4, 2), 2 * std::sqrt(2.0) + 4, 1e-12);
  EXPECT_FALSE(std::isfinite(dist(3, 2)));  // the wall itself
  const auto p = t.path(2 * 7 + 4);
  EXPECT_EQ(p.front(), 2 * 7 + 0);
  EXPECT_EQ(p.back(), 2 * 7 + 4);
  // Bad poses: off the map, inside the wall.
  EXPECT_THROW(travelTimes(b, Pose2{-3, 1, 0}), Error);
  try {
    travelTimes(b, Pose2{3.5, 2.5, 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not navigable"), std::string::npos) << e.what();
  }
}

TEST(Travel, NoCornerCuttingAndUnreachableRegions) {
  HandBundle h{3, 3, 1, {".#.", "#..", "..#"}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const TravelTimes t = travelTimes(b, Pose2{0.5, 0.5, 0});
  EXPECT_FALSE(std::isfinite(t.distance_m[2 * 3 + 0]));  // top-left: only a diagonal between walls
  EXPECT_DOUBLE_EQ(t.distance_m[1 * 3 + 1], 2.0);  // not √2: the diagonal would graze (0, 1)
}

TEST(Score, MatchesThePapersFormulaByHand) {
  // Two positions on a corridor; 10 cells. From (0.5, 0.5) facing 0: viewpoint 1 at 3 m sees
  // cells 0-5 (6 new), viewpoint 0 (here) sees cells 0-1.
  HandBundle h{4, 1, 1, {"...."}, 10, {{0, 1}, {}, {}, {0, 1, 2, 3, 4, 5}}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  SearchState s(b);
  s.explore(0);  // PrevA = 1 cell
  const Pose2 robot{0.5, 0.5, 0.0};
  const TravelTimes tt = travelTimes(b, robot);
  RobotOptions r;
  const Decision d = decide(b, s, tt, robot, Policy::kViewpointTime, r);
  // score = NewA / (TotalA − PrevA) / t: viewpoint 3: 5 / 9 / (3/0.3 + 0 + 1) = 5/99;
  // viewpoint 0: 1 / 9 / 1 = 1/9 (bigger: it is here and costs only the dwell).
  EXPECT_EQ(d.viewpoint, 0);
  EXPECT_NEAR(d.score, 1.0 / 9.0, 1e-12);
  EXPECT_NEAR(d.time_s, 1.0, 1e-12);
  s.explore(1);
  const Decision d2 = decide(b, s, tt, robot, Policy::kViewpointTime, r);
  EXPECT_EQ(d2.viewpoint, 3);
  EXPECT_NEAR(d2.score, 4.0 / 8.0 / (3.0 / 0.3 + 1.0), 1e-12);
  EXPECT_NEAR(d2.new_area_m2, 4 * 0.0025, 1e-12);
  EXPECT_NEAR(d2.path_m, 3.0, 1e-12);
}

TEST(Policies, NearTableVersusFarBiggerTable) {
  // Corridor of 12 cells; a near table (cells 0-9) seen from x = 2, a far, slightly bigger one
  // (cells 10-21) seen from x = 11. The robot stands at x = 0.
  std::vector<std::vector<int32_t>> v(12);
  for (int c = 0; c < 10; ++c) v[2].push_back(c);
  for (int c = 10; c < 22; ++c) v[11].push_back(c);
  HandBundle h{12, 1, 1, {"............"}, 22, v};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const RobotOptions r;
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kViewpointTime, r).viewpoint, 2);   // near, cheap
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kViewpointOnly, r).viewpoint, 11);  // biggest view
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontier, r).viewpoint, 2);        // nearest frontier
  // Blacklisting the near view, and bounding the search to the far half.
  DecideOptions d;
  d.blacklist = {2};
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kViewpointTime, r, d).viewpoint, 11);
  DecideOptions region;
  region.region = {{6, 0}, {12, 0}, {12, 1}, {6, 1}};
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kViewpointTime, r, region).viewpoint, 11);
}

TEST(Policies, UnreachableViewsAreNeverChosen) {
  // The only view of the cells lies behind a wall.
  HandBundle h{5, 1, 1, {"..#.."}, 4, {{}, {}, {}, {0, 1, 2, 3}}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  for (Policy p : {Policy::kViewpointTime, Policy::kViewpointOnly, Policy::kFrontier}) {
    const Decision d = decide(b, s, tt, robot, p, RobotOptions{});
    EXPECT_EQ(d.viewpoint, -1) << policyName(p);
    EXPECT_NE(d.why_none.find("no reachable viewpoint"), std::string::npos) << d.why_none;
  }
}

TEST(SearchState, IncrementalNewAreaEqualsFullRecomputeOverARandomEpisode) {
  // A random V over 400 viewpoints × 300 cells, 8 orientations.
  std::mt19937 rng(3);
  HandBundle h{10, 5, 8, std::vector<std::string>(5, ".........."), 300, {}};
  h.v.resize(400);
  for (auto& row : h.v) {
    std::set<int32_t> cells;
    const int n = std::uniform_int_distribution<int>(0, 40)(rng);
    for (int k = 0; k < n; ++k) cells.insert(std::uniform_int_distribution<int32_t>(0, 299)(rng));
    row.assign(cells.begin(), cells.end());
  }
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  SearchState s(b);
  std::uniform_int_distribution<int64_t> pick(0, b.viewpoints() - 1);
  for (int step = 0; step < 120; ++step) {
    s.observe(pick(rng));
    const std::vector<int32_t> full = s.recomputeNewArea();
    for (int64_t v = 0; v < b.viewpoints(); ++v)
      ASSERT_EQ(s.newArea(v), full[v]) << "step " << step;
  }
  EXPECT_GT(s.exploredCount(), 200);
  EXPECT_THROW(s.setExploredMask(std::vector<uint8_t>(7, 0)), Error);
}

TEST(Bundle, ForeignStaleAndDamagedBundlesAreRefused) {
  HandBundle h{3, 1, 1, {"..."}, 2, {{0}, {1}, {}}};
  const fs::path scratch = test::scratchDir();
  const fs::path dir = h.write(scratch / "b");
  EXPECT_THROW(Bundle::load(scratch / "none"), Error);
  const fs::path other = scratch / "map.bt";
  test::writeText(other, "not the map");
  BundleLoadOptions lo;
  lo.expected_map = other;
  try {
    Bundle::load(dir, lo);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("baked for another map"), std::string::npos) << e.what();
  }
  std::ifstream in(dir / "manifest.json");
  nlohmann::json m = nlohmann::json::parse(in);
  m["format_version"] = 2;
  std::ofstream(dir / "manifest.json") << m.dump();
  EXPECT_THROW(Bundle::load(dir), Error);
}

}  // namespace
}  // namespace vantage
