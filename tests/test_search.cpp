// The runtime against independent truth: travel times on hand-built grids, the score formula by
// hand, incremental NewA against a full CHOLMOD recompute, and each policy's choice where the
// right answer is obvious. Bundles are built by hand here (the runtime reads only files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <queue>
#include <random>
#include <set>

#include "hand_bundle.h"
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
using test::HandBundle;

constexpr Policy kAllPolicies[] = {Policy::kViewpointTime, Policy::kViewpointOnly,
                                   Policy::kFrontier, Policy::kFrontierClusters};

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

// The two-queue Dijkstra against a plain binary-heap Dijkstra written here, on a random grid
// with walls and islands: the same distances, bit for bit, and every path a chain of allowed
// steps whose lengths add up to its distance.
TEST(Travel, TheSameDistancesAsAHeapDijkstra) {
  const int W = 61, H = 43;
  std::mt19937 rng(7);
  std::vector<std::string> rows(H, std::string(W, '.'));
  for (auto& row : rows)
    for (char& c : row)
      if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.3) c = '#';
  rows[H / 2][W / 2] = '.';
  HandBundle h{W, H, 1, rows};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const TravelTimes t = travelTimes(b, Pose2{W / 2 + 0.5, H - 1 - H / 2 + 0.5, 0});
  auto free = [&](int u, int w) {
    return u >= 0 && w >= 0 && u < W && w < H && b.position_of_cell[w * W + u] >= 0;
  };
  std::vector<double> ref(static_cast<size_t>(W) * H, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  ref[t.start_cell] = 0;
  q.push({0, t.start_cell});
  while (!q.empty()) {
    const auto [d, c] = q.top();
    q.pop();
    if (d > ref[c]) continue;
    for (int dw = -1; dw <= 1; ++dw)
      for (int du = -1; du <= 1; ++du) {
        const int u = c % W + du, w = c / W + dw;
        if ((!du && !dw) || !free(u, w)) continue;
        if (du && dw && (!free(u, c / W) || !free(c % W, w))) continue;
        const double nd = d + (du && dw ? std::sqrt(2.0) : 1.0);
        if (nd < ref[w * W + u]) q.push({ref[w * W + u] = nd, w * W + u});
      }
  }
  int reachable = 0;
  for (int32_t c = 0; c < W * H; ++c) {
    ASSERT_EQ(t.distance_m[c], ref[c]) << "cell " << c;  // bit for bit, inf included
    if (!std::isfinite(ref[c])) continue;
    ++reachable;
    const std::vector<int32_t> path = t.path(c);
    ASSERT_EQ(path.front(), t.start_cell);
    ASSERT_EQ(path.back(), c);
    double length = 0;
    for (size_t i = 1; i < path.size(); ++i) {
      const int du = path[i] % W - path[i - 1] % W, dw = path[i] / W - path[i - 1] / W;
      ASSERT_TRUE(std::abs(du) <= 1 && std::abs(dw) <= 1 && (du || dw));
      length += (du && dw) ? std::sqrt(2.0) : 1.0;
    }
    EXPECT_NEAR(length, ref[c], 1e-9);
  }
  EXPECT_GT(reachable, 100);
}

// decideNearestFirst stops its Dijkstra once nothing farther can win: on random bundles, states,
// poses, blacklists and regions, its decision is decide's over the whole grid, field for field.
TEST(Decide, NearestFirstIsTheFullDecision) {
  std::mt19937 rng(11);
  int stopped_early = 0, compared = 0;
  for (int round = 0; round < 6; ++round) {
    const int W = 40, H = 25, O = 4;
    std::vector<std::string> rows(H, std::string(W, '.'));
    for (auto& row : rows)
      for (char& c : row)
        if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.2) c = '#';
    HandBundle h{W, H, O, rows};
    h.cells = 300;
    int navigable = 0;
    for (const auto& row : rows)
      navigable += static_cast<int>(std::count(row.begin(), row.end(), '.'));
    for (int v = 0; v < navigable * O; ++v) {
      std::set<int32_t> seen;
      const int n = std::uniform_int_distribution<int>(0, round % 2 ? 3 : 12)(rng);
      for (int i = 0; i < n; ++i)
        seen.insert(std::uniform_int_distribution<int32_t>(0, h.cells - 1)(rng));
      h.v.emplace_back(seen.begin(), seen.end());
    }
    const Bundle b = Bundle::load(h.write(test::scratchDir() / ("b" + std::to_string(round))));
    SearchState s(b);
    for (int64_t c = 0; c < b.cells(); ++c)
      if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.1 * round) s.explore(c);
    RobotOptions r;
    for (int k = 0; k < 40; ++k) {
      const auto& p0 =
          b.positions[std::uniform_int_distribution<size_t>(0, b.positions.size() - 1)(rng)];
      const Pose2 pose{p0[0], p0[1], std::uniform_real_distribution<double>(-3, 3)(rng)};
      DecideOptions d;
      d.camera_tilt_rad = 0;
      if (k % 3 == 1)
        for (int i = 0; i < 30; ++i)
          d.blacklist.push_back(std::uniform_int_distribution<int64_t>(0, b.viewpoints() - 1)(rng));
      if (k % 5 == 2) d.region = {{0, 0}, {W * 0.6, 0}, {W * 0.6, H * 0.7}, {0, H * 0.7}};
      const TravelTimes full_tt = travelTimes(b, pose);
      const Decision full = decide(b, s, full_tt, pose, Policy::kViewpointTime, r, d);
      TravelTimes part;
      const Decision fast = decideNearestFirst(b, s, pose, r, d, &part);
      ++compared;
      EXPECT_EQ(fast.viewpoint, full.viewpoint);
      EXPECT_EQ(fast.score, full.score);
      EXPECT_EQ(fast.time_s, full.time_s);
      EXPECT_EQ(fast.path_m, full.path_m);
      EXPECT_EQ(fast.new_area_m2, full.new_area_m2);
      EXPECT_EQ(fast.why_none, full.why_none) << noneReasonText(fast.why_none);
      if (full.viewpoint >= 0) {
        const int32_t cell = b.cell_of_position[full.viewpoint / O];
        EXPECT_EQ(part.path(cell), full_tt.path(cell));
      }
      // Every distance it kept is final; the rest are +inf.
      int kept = 0, reachable = 0;
      for (size_t c = 0; c < part.distance_m.size(); ++c) {
        if (std::isfinite(full_tt.distance_m[c])) ++reachable;
        if (!std::isfinite(part.distance_m[c])) continue;
        ++kept;
        EXPECT_EQ(part.distance_m[c], full_tt.distance_m[c]);
      }
      if (kept < reachable) ++stopped_early;
    }
  }
  std::cout << stopped_early << " of " << compared << " decisions stopped before the whole grid\n";
  EXPECT_GT(stopped_early, compared / 4);  // the point of it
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

TEST(Score, TiltingTheCameraTakesTimeWhileTheBaseTurns) {
  // One position, 2 yaws × 3 tilts (-20°, 0°, 30°): viewpoint time = dwell + the longer of the
  // turn and the tilt.
  HandBundle h{1, 1, 6, {"."}, 1};
  h.tilts_deg = {-20, 0, 30};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  ASSERT_EQ(b.orientations, 6);
  const Pose2 robot{0.5, 0.5, 0.0};
  const TravelTimes tt = travelTimes(b, robot);
  RobotOptions r;
  r.tilt_radps = 0.5;
  const double deg = M_PI / 180;
  // Orientation 2: yaw 0, tilt 30° from 0: 30° / 0.5 rad/s, no turn.
  EXPECT_NEAR(viewpointTime(b, tt, robot, 2, r), 1.0 + 30 * deg / 0.5, 1e-6);
  // From a camera at -20°: 50°.
  EXPECT_NEAR(viewpointTime(b, tt, robot, 2, r, -20 * deg), 1.0 + 50 * deg / 0.5, 1e-6);
  // Orientation 4: yaw π (π / 0.6 rad/s = 5.2 s) and tilt 0: the turn is the longer.
  EXPECT_NEAR(viewpointTime(b, tt, robot, 4, r, -20 * deg), 1.0 + M_PI / 0.6, 1e-6);
  // Orientation 1: no turn, no tilt: the dwell alone.
  EXPECT_NEAR(viewpointTime(b, tt, robot, 1, r), 1.0, 1e-6);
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
  // Each cell lies alone (one-cell clusters, all short): near 3 · 2 − 0.05 beats far 3 · 11 − 0.05.
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontierClusters, r).viewpoint, 2);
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
  for (Policy p : kAllPolicies) {
    const Decision d = decide(b, s, tt, robot, p, RobotOptions{});
    EXPECT_EQ(d.viewpoint, -1) << policyName(p);
    EXPECT_EQ(d.why_none, NoneReason::kNoNewArea) << noneReasonText(d.why_none);
  }
}

/// Target row of map cell (i, j) (0.05 m cells) on a container.
std::array<float, 4> mapCell(int i, int j, float container) {
  return {10 + (i + 0.5f) * 0.05f, 10 + (j + 0.5f) * 0.05f, 0.75f, container};
}

/// Appends a strip of n map cells from (i, j) along +i on a container; returns its first cell.
int32_t addStrip(std::vector<std::array<float, 4>>* t, int i, int j, int n, float container) {
  const auto first = static_cast<int32_t>(t->size());
  for (int k = 0; k < n; ++k) t->push_back(mapCell(i + k, j, container));
  return first;
}

/// Cells first .. first + n − 1.
std::vector<int32_t> range(int32_t first, int n) {
  std::vector<int32_t> r(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) r[k] = first + k;
  return r;
}

TEST(FrontierClusters, EightConnectedWithinOneContainer) {
  std::vector<std::array<float, 4>> t;
  addStrip(&t, 0, 0, 6, 1);       // cells 0-5
  addStrip(&t, 0, 3, 6, 1);       // cells 6-11: same container, two rows apart
  addStrip(&t, 6, 1, 3, 2);       // cells 12-14: touches cell 5 diagonally, container 2
  t.push_back(mapCell(6, 4, 1));  // cell 15: diagonal to cell 11, same container
  for (int j = 0; j < 3; ++j)     // cells 16-27: a 4 × 3 table, container 3
    addStrip(&t, 20, j, 4, 3);
  HandBundle h{3, 1, 1, {"..."}, static_cast<int64_t>(t.size()), {{0}}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  SearchState s(b);
  // The table's two inner cells (21, 1) and (22, 1) are no frontier: their 4 neighbours are its
  // own.
  std::vector<int32_t> ring = range(16, 12);
  ring.erase(std::remove_if(ring.begin(), ring.end(), [](int32_t c) { return c == 21 || c == 22; }),
             ring.end());
  std::vector<int32_t> second = range(6, 6);
  second.push_back(15);
  EXPECT_EQ(frontierClusters(b, s),
            (std::vector<std::vector<int32_t>>{range(0, 6), second, range(12, 3), ring}));
  // Exploring the table's column i = 21 cuts it in two: column 20 and columns 22-23.
  for (int32_t c : {17, 21, 25}) s.explore(c);
  const auto after = frontierClusters(b, s);
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[3], (std::vector<int32_t>{16, 20, 24}));
  EXPECT_EQ(after[4], (std::vector<int32_t>{18, 19, 22, 23, 26, 27}));
}

TEST(FrontierClusters, GainPicksTheLongFarClusterAndDistanceTheShortNearOne) {
  // Corridor; the robot at x = 0. Near: 12 cells (0.6 m) seen from x = 1; far: 100 cells (5 m)
  // seen from x = 2.
  std::vector<std::array<float, 4>> t;
  const int32_t near = addStrip(&t, 0, 0, 12, 1), far = addStrip(&t, 0, 10, 100, 2);
  HandBundle h{4, 1, 1, {"...."}, 112, {{}, range(near, 12), range(far, 100), {}}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const RobotOptions r;
  // explore_lite's defaults: near 3.0 · 1 − 1.0 · 0.6 = 2.4, far 3.0 · 2 − 1.0 · 5 = 1.
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, r);
  EXPECT_EQ(d.viewpoint, 2);
  EXPECT_NEAR(d.score, -1.0, 1e-9);
  EXPECT_NEAR(d.new_area_m2, 100 * 0.0025, 1e-12);
  EXPECT_NEAR(d.time_s, 2 / 0.3 + 1, 1e-12);
  EXPECT_NEAR(d.path_m, 2.0, 1e-12);
  // Distance weighted 10: near 10 − 0.6 = 9.4, far 20 − 5 = 15.
  DecideOptions o;
  o.frontier.potential_scale = 10;
  const Decision n = decide(b, s, tt, robot, Policy::kFrontierClusters, r, o);
  EXPECT_EQ(n.viewpoint, 1);
  EXPECT_NEAR(n.score, -9.4, 1e-9);
  o.frontier.potential_scale = -1;
  EXPECT_THROW(decide(b, s, tt, robot, Policy::kFrontierClusters, r, o), Error);
}

TEST(FrontierClusters, DistanceIsThePathNotTheStraightLine) {
  // A wall between the robot (0, 0) and the view of A at (2, 0): 2 m straight, 6 m around the
  // wall. B is seen from (0, 2), 2 m up. A: 20 cells (1 m), B: 10 cells (0.5 m).
  // Path: A 3 · 6 − 1 = 17, B 3 · 2 − 0.5 = 5.5 → B (straight lines would give A 5 < B 5.5).
  std::vector<std::array<float, 4>> t;
  const int32_t a = addStrip(&t, 0, 0, 20, 1), bb = addStrip(&t, 0, 5, 10, 2);
  // Positions: (0,0) 0, (2,0) 1, (0,1) 2, (2,1) 3, (0,2) 4, (1,2) 5, (2,2) 6.
  HandBundle h{3, 3, 1, {"...", ".#.", ".#."}, 30, {{}, range(a, 20), {}, {}, range(bb, 10)}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, RobotOptions{});
  EXPECT_EQ(d.viewpoint, 4);
  EXPECT_NEAR(d.score, -5.5, 1e-9);
}

TEST(FrontierClusters, GoalIsTheViewThatSeesMostOfTheCluster) {
  // One 12-cell cluster: x = 1 sees 3 of it, x = 3 and x = 4 see 8 each (x = 3 is quicker).
  // Cost from the nearest view: 3 · 1 − 0.6 = 2.4.
  std::vector<std::array<float, 4>> t;
  addStrip(&t, 0, 0, 12, 1);
  HandBundle h{5, 1, 1, {"....."}, 12, {{}, range(0, 3), {}, range(0, 8), range(4, 8)}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const RobotOptions r;
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, r);
  EXPECT_EQ(d.viewpoint, 3);
  EXPECT_NEAR(d.score, -2.4, 1e-9);
  EXPECT_NEAR(d.time_s, 3 / 0.3 + 1, 1e-12);
  EXPECT_NEAR(d.path_m, 3.0, 1e-12);
  DecideOptions o;
  o.blacklist = {3};
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontierClusters, r, o).viewpoint, 4);
  o.blacklist = {3, 4};
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontierClusters, r, o).viewpoint, 1);
  DecideOptions region;
  region.region = {{3.8, 0}, {5, 0}, {5, 1}, {3.8, 1}};
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontierClusters, r, region).viewpoint, 4);
}

TEST(FrontierClusters, ClustersWithoutAnEligibleViewAreDropped) {
  // Corridor "..#..": C (100 cells) is seen from here (x = 0, cost 0 − 5 = −5), B (100 cells)
  // only from behind the wall (x = 3), A (12 cells) from x = 1 (cost 3 − 0.6 = 2.4).
  std::vector<std::array<float, 4>> t;
  const int32_t a = addStrip(&t, 0, 0, 12, 1), bb = addStrip(&t, 0, 5, 100, 2),
                c = addStrip(&t, 0, 10, 100, 3);
  // Positions: x = 0 → 0, 1 → 1, 3 → 2, 4 → 3.
  HandBundle h{5, 1, 1, {"..#.."}, 212, {range(c, 100), range(a, 12), range(bb, 100), {}}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const RobotOptions r;
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, r);
  EXPECT_EQ(d.viewpoint, 0);
  EXPECT_NEAR(d.score, 5.0, 1e-9);
  // C's only view blacklisted (a failed goal): C is dropped, and B has no reachable view: A.
  DecideOptions o;
  o.blacklist = {0};
  const Decision e = decide(b, s, tt, robot, Policy::kFrontierClusters, r, o);
  EXPECT_EQ(e.viewpoint, 1);
  EXPECT_NEAR(e.score, -2.4, 1e-9);
  o.blacklist = {0, 1};
  const Decision none = decide(b, s, tt, robot, Policy::kFrontierClusters, r, o);
  EXPECT_EQ(none.viewpoint, -1);
  EXPECT_EQ(none.why_none, NoneReason::kNoViewpointReachable) << noneReasonText(none.why_none);
}

TEST(FrontierClusters, ShortClustersWaitUntilNothingLongerIsLeft) {
  // A 1-cell cluster (0.05 m < min_frontier_size_m 0.5) at x = 1, cost 3 − 0.05 = 2.95; a 12-cell
  // one at x = 3, cost 9 − 0.6 = 8.4. The short one only once the long one is explored.
  std::vector<std::array<float, 4>> t;
  const int32_t tiny = addStrip(&t, 0, 0, 1, 1), strip = addStrip(&t, 0, 5, 12, 2);
  HandBundle h{4, 1, 1, {"...."}, 13, {{}, {tiny}, {}, range(strip, 12)}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const RobotOptions r;
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, r);
  EXPECT_EQ(d.viewpoint, 3);
  EXPECT_NEAR(d.score, -8.4, 1e-9);
  DecideOptions any_size;
  any_size.frontier.min_frontier_size_m = 0;
  EXPECT_EQ(decide(b, s, tt, robot, Policy::kFrontierClusters, r, any_size).viewpoint, 1);
  s.observe(3);
  const Decision e = decide(b, s, tt, robot, Policy::kFrontierClusters, r);
  EXPECT_EQ(e.viewpoint, 1);
  EXPECT_NEAR(e.score, -2.95, 1e-9);
}

TEST(FrontierClusters, ACellWalledInByCellsNoViewSeesIsStillExplored) {
  // A 3 × 3 table whose ring no view sees: its centre is never a frontier cell. The nearest
  // frontier view stops there; frontier_clusters clusters the unexplored cells in view instead.
  std::vector<std::array<float, 4>> t;
  for (int j = 0; j < 3; ++j) addStrip(&t, 0, j, 3, 1);
  HandBundle h{2, 1, 1, {".."}, 9, {{}, {4}}, t};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const SearchState s(b);
  const Pose2 robot{0.5, 0.5, 0};
  const TravelTimes tt = travelTimes(b, robot);
  const Decision f = decide(b, s, tt, robot, Policy::kFrontier, RobotOptions{});
  EXPECT_EQ(f.viewpoint, -1);
  EXPECT_EQ(f.why_none, NoneReason::kNoFrontier) << noneReasonText(f.why_none);
  const Decision d = decide(b, s, tt, robot, Policy::kFrontierClusters, RobotOptions{});
  EXPECT_EQ(d.viewpoint, 1);
  EXPECT_NEAR(d.score, -(3.0 * 1 - 0.05), 1e-9);
}

TEST(Policies, AnEpisodeExploresEverythingAReachableViewSees) {
  // Three containers (a 8 × 6 and a 5 × 5 table, a 12-cell shelf edge), random V over a 10 × 5
  // grid with 4 orientations, a wall that cuts off the east part. Each policy, run to its end
  // with the ideal sensor and visited views blacklisted, explores exactly the union of the rows
  // of V of the reachable viewpoints.
  std::vector<std::array<float, 4>> t;
  for (int j = 0; j < 6; ++j) addStrip(&t, 0, j, 8, 1);
  for (int j = 0; j < 5; ++j) addStrip(&t, 20, j, 5, 2);
  addStrip(&t, 0, 20, 12, 3);
  const auto M = static_cast<int32_t>(t.size());
  std::mt19937 rng(7);
  HandBundle h{10, 5, 4, std::vector<std::string>(5, "......#..."), M, {}, t};
  // Views west of the wall (the first 6 positions of each row) never see every 4th cell.
  h.v.resize(5 * 9 * 4);
  for (size_t v = 0; v < h.v.size(); ++v) {
    const bool west = v / 4 % 9 < 6;
    std::set<int32_t> cells;
    const int n = std::uniform_int_distribution<int>(0, 12)(rng);
    for (int k = 0; k < n; ++k) {
      const int32_t c = std::uniform_int_distribution<int32_t>(0, M - 1)(rng);
      if (!west || c % 4 != 0) cells.insert(c);
    }
    h.v[v].assign(cells.begin(), cells.end());
  }
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "b"));
  const Pose2 start{0.5, 0.5, 0};
  const TravelTimes t0 = travelTimes(b, start);
  std::set<int32_t> reachable_cells;
  for (int64_t v = 0; v < b.viewpoints(); ++v)
    if (std::isfinite(t0.distance_m[b.cell_of_position[v / b.orientations]]))
      reachable_cells.insert(h.v[v].begin(), h.v[v].end());
  ASSERT_LT(static_cast<int32_t>(reachable_cells.size()), M);  // the wall hides some
  for (Policy p : kAllPolicies) {
    SearchState s(b);
    Pose2 pose = start;
    DecideOptions visited;
    Decision d;
    for (int step = 0; step < 500; ++step) {
      d = decide(b, s, travelTimes(b, pose), pose, p, RobotOptions{}, visited);
      if (d.viewpoint < 0) break;
      EXPECT_GT(d.new_area_m2, 0) << policyName(p);
      visited.blacklist.push_back(d.viewpoint);
      s.observe(d.viewpoint);
      const int64_t q = d.viewpoint / b.orientations;
      pose = Pose2{b.positions[q][0], b.positions[q][1], b.yaw_rad[d.viewpoint % b.orientations]};
    }
    EXPECT_EQ(s.exploredCount(), static_cast<int64_t>(reachable_cells.size())) << policyName(p);
    EXPECT_EQ(d.viewpoint, -1) << policyName(p);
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
  m["format_version"] = 1;  // a bundle of the previous format (plain CSR V)
  std::ofstream(dir / "manifest.json") << m.dump();
  EXPECT_THROW(Bundle::load(dir), Error);
}

}  // namespace
}  // namespace vantage
