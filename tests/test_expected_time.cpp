// The expected_time policy (issue 31): the min-latency cost against hand-computed sums, the
// subset DP against brute force over every order, the planner against the DP on random small
// instances (≥ 95% optimal, never worse than a seed), priors, and whole searches on hand bundles
// against the clairvoyant lower bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "hand_bundle.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/npy.h"
#include "vantage/runtime/expected_time.h"
#include "vantage/runtime/latency.h"
#include "vantage/runtime/prior.h"
#include "vantage/runtime/session.h"

namespace vantage {
namespace {

using test::HandBundle;

/// A random instance: k views at random points of a 12 × 12 m floor (times: distance / 0.3 m/s
/// + 1 s to take the view), `atoms` atoms of random mass, each seen by 1 to 3 random views, and
/// now and then a mass no view sees.
LatencyProblem randomInstance(std::mt19937* rng, int k, int atoms) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 2>> at(static_cast<size_t>(k));
  for (auto& p : at) p = {12 * u(*rng), 12 * u(*rng)};
  const std::array<double, 2> robot{12 * u(*rng), 12 * u(*rng)};
  const auto t = [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1]) / 0.3 + 1.0;
  };
  LatencyProblem p;
  p.view_atoms.resize(static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) {
    p.start_time.push_back(t(robot, at[j]));
    for (int m = 0; m < k; ++m) p.travel.push_back(t(at[j], at[m]));
  }
  for (int a = 0; a < atoms; ++a) {
    p.atom_mass.push_back(u(*rng) * u(*rng));
    const int n = std::uniform_int_distribution<int>(1, 3)(*rng);
    for (int i = 0; i < n; ++i) {
      auto& list = p.view_atoms[std::uniform_int_distribution<int>(0, k - 1)(*rng)];
      if (list.empty() || list.back() != a) list.push_back(a);
    }
  }
  if (u(*rng) < 0.3) p.residual_mass = 0.2 * u(*rng);
  return p;
}

/// The optimum by brute force: every ordered subset of the views (tiny instances only).
double bruteForce(const LatencyProblem& p) {
  const int k = p.views();
  double best = std::numeric_limits<double>::infinity();
  for (uint32_t s = 0; s < (1u << k); ++s) {
    std::vector<int32_t> order;
    for (int v = 0; v < k; ++v)
      if (s & (1u << v)) order.push_back(v);
    do {
      best = std::min(best, latencyCost(p, order));
    } while (std::next_permutation(order.begin(), order.end()));
  }
  return best;
}

TEST(Latency, CostIsTheSumOfUnseenMassTimesEachLeg) {
  // Two views: A sees atom 0 (mass 0.6), B atom 1 (0.3); 0.1 no view sees.
  LatencyProblem p;
  p.start_time = {2, 5};
  p.travel = {0, 4, 4, 0};
  p.atom_mass = {0.6, 0.3};
  p.view_atoms = {{0}, {1}};
  p.residual_mass = 0.1;
  // A then B: 1.0·2 + 0.4·4 = 3.6; B then A: 1.0·5 + 0.7·4 = 7.8.
  EXPECT_DOUBLE_EQ(latencyCost(p, {0, 1}), 3.6);
  EXPECT_DOUBLE_EQ(latencyCost(p, {1, 0}), 7.8);
  EXPECT_TRUE(std::isinf(latencyCost(p, {0})));        // atom 1 left unseen
  EXPECT_TRUE(std::isinf(latencyCost(p, {0, 1, 0})));  // a view twice
  EXPECT_TRUE(std::isinf(latencyCost(p, {0, 2})));     // not a view
  const LatencyPlan exact = exactLatency(p);
  EXPECT_EQ(exact.order, (std::vector<int32_t>{0, 1}));
  EXPECT_DOUBLE_EQ(exact.cost, 3.6);
  p.travel = {0, 4};  // not views²
  EXPECT_THROW(latencyCost(p, {0}), Error);
}

TEST(Latency, TheSubsetDpIsTheBruteForceOptimum) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const LatencyProblem p = randomInstance(&rng, 2 + trial % 5, 3 + trial % 6);
    const LatencyPlan dp = exactLatency(p);
    EXPECT_NEAR(dp.cost, bruteForce(p), 1e-9 * std::max(1.0, dp.cost)) << "trial " << trial;
    EXPECT_NEAR(latencyCost(p, dp.order), dp.cost, 1e-9 * std::max(1.0, dp.cost));
  }
}

TEST(Latency, ThePlannerReachesTheOptimumOnSmallInstancesAndNeverLosesToASeed) {
  std::mt19937 rng(3);
  int optimal = 0, n = 0;
  double worst = 1;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 6 + trial % 11;  // 6 to 16 views
    const LatencyProblem p = randomInstance(&rng, k, 2 * k);
    const LatencyPlan dp = exactLatency(p);
    // A warm start from a random order, as a stale plan would be.
    std::vector<int32_t> previous(static_cast<size_t>(k));
    std::iota(previous.begin(), previous.end(), 0);
    std::shuffle(previous.begin(), previous.end(), rng);
    const LatencyPlan plan = planLatency(p, {}, previous);
    worst = std::max(worst, plan.cost / dp.cost);
    ASSERT_TRUE(std::isfinite(plan.cost));
    EXPECT_NEAR(latencyCost(p, plan.order), plan.cost, 1e-9 * plan.cost);
    EXPECT_GE(plan.cost, dp.cost * (1 - 1e-9));  // nothing beats the optimum
    for (const LatencySeed& s : plan.seeds) EXPECT_LE(plan.cost, s.cost) << s.name;
    ++n;
    optimal += plan.cost <= dp.cost * (1 + 1e-9);
  }
  EXPECT_GE(optimal, 0.95 * n) << optimal << " of " << n << " optimal";
  std::cout << "[ planner  ] optimal on " << optimal << " of " << n
            << " random instances; the worst within " << 100 * (worst - 1) << "% of the optimum\n";
}

TEST(Latency, RefusesBadOptionsAndInstances) {
  LatencyOptions o;
  o.max_evaluations = -1;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("max_evaluations"), std::string::npos);
  LatencyProblem p;
  p.start_time = {1};
  p.travel = {0};
  p.atom_mass = {-1};
  p.view_atoms = {{0}};
  EXPECT_NE(p.check().find("mass"), std::string::npos);
  EXPECT_THROW(planLatency(p), Error);
  LatencyProblem big;
  big.start_time.assign(kMaxExactViews + 1, 1.0);
  big.travel.assign((kMaxExactViews + 1) * (kMaxExactViews + 1), 1.0);
  big.view_atoms.resize(kMaxExactViews + 1);
  EXPECT_THROW(exactLatency(big), Error);
}

/// A corridor 12 × 3 m, one orientation, with two containers: container 1 (a table, cells 0-9)
/// seen from the west end, container 2 (a counter, cells 10-19) from the east end; the middle
/// sees a few cells of each.
HandBundle corridor() {
  HandBundle h{12, 3, 1, {"............", "............", "............"}};
  h.cells = 20;
  for (int64_t c = 0; c < 20; ++c)
    h.targets.push_back({static_cast<float>(100 + c), 100.0f, 0.75f, c < 10 ? 1.0f : 2.0f});
  h.classes = {"table", "counter"};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 12; ++x) {
      std::vector<int32_t> row;
      if (x <= 1)
        for (int c = 0; c < 10; ++c) row.push_back(c);
      else if (x >= 10)
        for (int c = 10; c < 20; ++c) row.push_back(c);
      else if (x == 6)
        row = {4, 5, 14, 15};
      h.v.push_back(row);
    }
  return h;
}

TEST(Prior, ObjectWeightsSpreadOverTheirClassesCells) {
  const Bundle b = Bundle::load(corridor().write(test::scratchDir() / "b"));
  const Prior u = uniformPrior(b);
  EXPECT_DOUBLE_EQ(u.mass[3], 1.0 / 20);
  // table 0.6, counter 0.2, high_table 0.2 (no cell of it here: renormalised away).
  const Prior o = objectPrior(b, "mug", {{"table", 0.6}, {"counter", 0.2}, {"high_table", 0.2}});
  EXPECT_NEAR(o.mass[0], 0.75 / 10, 1e-12);
  EXPECT_NEAR(o.mass[15], 0.25 / 10, 1e-12);
  EXPECT_EQ(o.source["kind"], "object");
  EXPECT_FALSE(o.source["weights"].contains("high_table"));
  EXPECT_THROW(objectPrior(b, "mug", {{"high_table", 1.0}}), Error);
  EXPECT_THROW(objectPrior(b, "mug", {{"table", -1.0}}), Error);
  // A file: of this bundle's size, finite, ≥ 0, some mass.
  const auto dir = test::scratchDir();
  std::vector<float> w(20, 0.0f);
  w[12] = 3.0f;
  w[13] = 1.0f;
  writeNpy(dir / "p.npy", {20}, w);
  const Prior f = readPrior(b, dir / "p.npy");
  EXPECT_NEAR(f.mass[12], 0.75, 1e-12);
  EXPECT_EQ(f.source["kind"], "file");
  writeNpy(dir / "short.npy", {19}, std::vector<float>(19, 1.0f));
  writeNpy(dir / "zero.npy", {20}, std::vector<float>(20, 0.0f));
  w[2] = std::nanf("");
  writeNpy(dir / "nan.npy", {20}, w);
  for (const char* bad : {"short.npy", "zero.npy", "nan.npy"}) {
    try {
      readPrior(b, dir / bad);
      ADD_FAILURE() << bad << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  // A session refuses a prior of another size.
  SessionOptions so;
  so.prior.mass.assign(7, 1.0);
  EXPECT_THROW(SearchSession(b, so), Error);
}

TEST(ExpectedTime, FollowsThePriorWhereTheGreedyRuleFollowsTheArea) {
  const Bundle b = Bundle::load(corridor().write(test::scratchDir() / "b"));
  // From the middle, west and east are as far; the prior puts 90% on the counter (east).
  SessionOptions so;
  so.policy = Policy::kExpectedTime;
  so.prior = objectPrior(b, "mug", {{"table", 0.1}, {"counter", 0.9}});
  SearchSession s(b, so);
  const Pose2 middle{6.5, 1.5, 0};
  // Which end the plan visits first (the middle's own view, 4 cells for 1 s, may come before).
  const auto first_end = [&](const Plan& p) {
    for (const int64_t v : p.sequence)
      if (b.viewPose(v).x_m >= 10 || b.viewPose(v).x_m <= 2) return b.viewPose(v).x_m;
    return -1.0;
  };
  const Plan p = s.plan(middle);
  ASSERT_FALSE(p.done());
  EXPECT_GE(first_end(p), 10.0) << "the counter's end first";
  EXPECT_FALSE(p.fallback);
  EXPECT_TRUE(std::isfinite(p.expected_time_s));
  EXPECT_EQ(p.sequence.front(), p.decision.viewpoint);
  const nlohmann::json j = planToJson(p);
  EXPECT_EQ(j["policy"], "expected_time");
  EXPECT_TRUE(j["plan"].is_array());
  // The prior mirrored: the table's end first.
  so.prior = objectPrior(b, "mug", {{"table", 0.9}, {"counter", 0.1}});
  const double west = first_end(SearchSession(b, so).plan(middle));
  EXPECT_GE(west, 0.0);
  EXPECT_LE(west, 2.0);
  // decide() alone cannot plan it.
  SearchState st(b);
  EXPECT_THROW(decide(b, st, travelTimes(b, middle), middle, Policy::kExpectedTime, {}), Error);
  EXPECT_EQ(parsePolicy("expected_time"), Policy::kExpectedTime);
  EXPECT_STREQ(policyName(Policy::kExpectedTime), "expected_time");
}

/// A random hand bundle as in test_session: W × H grid, 20% blocked, random rows of V.
HandBundle randomGrid(std::mt19937* rng) {
  const int W = 20, H = 14, O = 4;
  std::vector<std::string> rows(H, std::string(W, '.'));
  for (auto& row : rows)
    for (char& c : row)
      if (std::uniform_real_distribution<double>(0, 1)(*rng) < 0.15) c = '#';
  rows[H - 1][0] = '.';
  HandBundle h{W, H, O, rows};
  h.cells = 150;
  int navigable = 0;
  for (const auto& row : rows)
    navigable += static_cast<int>(std::count(row.begin(), row.end(), '.'));
  for (int v = 0; v < navigable * O; ++v) {
    std::set<int32_t> seen;
    const int n = std::uniform_int_distribution<int>(0, 10)(*rng);
    const int32_t around = std::uniform_int_distribution<int32_t>(0, 149)(*rng);
    for (int i = 0; i < n; ++i)
      seen.insert(std::clamp(around + std::uniform_int_distribution<int32_t>(-8, 8)(*rng), 0, 149));
    h.v.emplace_back(seen.begin(), seen.end());
  }
  return h;
}

TEST(ExpectedTime, SearchesEndAsTheOthersDoAndNoPolicyBeatsTheClairvoyantBound) {
  std::mt19937 rng(17);
  for (int round = 0; round < 3; ++round) {
    const Bundle b =
        Bundle::load(randomGrid(&rng).write(test::scratchDir() / std::to_string(round)));
    const Pose2 start{b.positions[0][0], b.positions[0][1], 0.0};
    const Prior prior = uniformPrior(b);
    const TravelTimes tt = travelTimes(b, start);
    // The bound by hand: per cell the quickest view of it from the start.
    std::vector<double> bound(static_cast<size_t>(b.cells()),
                              std::numeric_limits<double>::infinity());
    for (int64_t v = 0; v < b.viewpoints(); ++v)
      if (std::isfinite(tt.distance_m[b.cell_of_position[b.positionOf(v)]]))
        for (const int32_t c : b.visibility().row(v))
          bound[c] = std::min(bound[c], viewpointTime(b, tt, start, v, RobotOptions{}));
    std::map<Policy, int64_t> explored;
    for (const Policy p :
         {Policy::kViewpointTime, Policy::kFrontierClusters, Policy::kExpectedTime}) {
      SessionOptions so;
      so.policy = p;
      SearchSession s(b, so);
      Pose2 pose = start;
      double t = 0;
      std::vector<double> first(static_cast<size_t>(b.cells()),
                                std::numeric_limits<double>::infinity());
      for (int step = 0; step < 2000; ++step) {
        const Plan plan = s.next(pose);
        if (plan.done()) break;
        t += plan.decision.time_s;
        for (const int32_t c : s.taken(plan.decision.viewpoint).new_cells) first[c] = t;
        pose = plan.view;
      }
      explored[p] = s.search().exploredCount();
      for (int64_t c = 0; c < b.cells(); ++c) {
        EXPECT_EQ(std::isfinite(first[c]), std::isfinite(bound[c]))
            << policyName(p) << " cell " << c;
        if (std::isfinite(first[c])) {
          EXPECT_GE(first[c], bound[c] - 1e-9) << policyName(p);
        }
      }
    }
    EXPECT_EQ(explored[Policy::kExpectedTime], explored[Policy::kViewpointTime]);
  }
}

TEST(ExpectedTime, TheFirstPlanModelsTheSearchItStarts) {
  // With the ideal sensor and nothing left outside the key views, the search takes the planned
  // views in order (each replan keeps the rest of the plan, or finds a better one), so the
  // realised E[T] is at most the first plan's.
  const Bundle b = Bundle::load(corridor().write(test::scratchDir() / "b"));
  SessionOptions so;
  so.policy = Policy::kExpectedTime;
  SearchSession s(b, so);
  Pose2 pose{5.5, 0.5, 0};
  const Plan first = s.plan(pose);
  ASSERT_FALSE(first.done());
  double t = 0, weighted = 0;
  for (int step = 0; step < 50; ++step) {
    const Plan plan = s.next(pose);
    if (plan.done()) break;
    t += plan.decision.time_s;
    weighted += t * static_cast<double>(s.taken(plan.decision.viewpoint).new_cells.size()) / 20.0;
    pose = plan.view;
  }
  EXPECT_EQ(s.search().exploredCount(), 20);
  EXPECT_LE(weighted, first.expected_time_s + 1e-9);
}

TEST(ExpectedTime, KeyViewsCoverWhatTheBundleSeesAndPruneDominatedOrientations) {
  std::mt19937 rng(29);
  const Bundle b = Bundle::load(randomGrid(&rng).write(test::scratchDir() / "b"));
  const Prior prior = uniformPrior(b);
  KeyViewOptions o;
  o.min_new_cells = 1;
  o.spacing_m = 0;
  const KeyViews k = selectKeyViews(b, prior.mass, RobotOptions{}, o);
  ASSERT_FALSE(k.views.empty());
  EXPECT_DOUBLE_EQ(k.covered_share, 1.0);  // every cell a view sees, some key view sees
  EXPECT_EQ(k.travel_s.size(), k.views.size() * k.views.size());
  // No key view's cells are all in another orientation's of its position.
  for (const int64_t v : k.views)
    for (int q = 0; q < b.orientations; ++q) {
      const int64_t w = b.viewIndex(b.positionOf(v), q);
      if (w == v) continue;
      const auto rv = b.visibility().row(v), rw = b.visibility().row(w);
      EXPECT_FALSE(rw.size() > rv.size() &&
                   std::includes(rw.begin(), rw.end(), rv.begin(), rv.end()))
          << v << " is dominated by " << w;
    }
  // The table against travelTimes + viewpointTime from each key view.
  for (size_t j = 0; j < k.views.size(); j += 7) {
    const Pose2 at = b.viewPose(k.views[j]);
    const TravelTimes tt = travelTimes(b, at);
    for (size_t m = 0; m < k.views.size(); m += 5)
      EXPECT_DOUBLE_EQ(k.time(j, m), viewpointTime(b, tt, at, k.views[m], RobotOptions{}));
  }
  KeyViewOptions bad;
  bad.max_views = 0;
  EXPECT_THROW(selectKeyViews(b, prior.mass, RobotOptions{}, bad), Error);
}

}  // namespace
}  // namespace vantage
