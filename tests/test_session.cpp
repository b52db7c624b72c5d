// SearchSession: a whole search against the search's own parts driven by hand (decide, the
// travel times, giveUpMissed: the simulator's loop as it was written before the session), its
// validation, and a state saved and restored mid-search.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "hand_bundle.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/runtime/session.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::HandBundle;

/// A random W × H grid with O orientations, 20% blocked, each view seeing up to 12 of 200 cells.
HandBundle randomBundle(std::mt19937* rng, int W = 24, int H = 16, int O = 4) {
  std::vector<std::string> rows(H, std::string(W, '.'));
  for (auto& row : rows)
    for (char& c : row)
      if (std::uniform_real_distribution<double>(0, 1)(*rng) < 0.2) c = '#';
  rows[0][0] = '.';
  HandBundle h{W, H, O, rows};
  h.cells = 200;
  int navigable = 0;
  for (const auto& row : rows)
    navigable += static_cast<int>(std::count(row.begin(), row.end(), '.'));
  for (int v = 0; v < navigable * O; ++v) {
    std::set<int32_t> seen;
    const int n = std::uniform_int_distribution<int>(0, 12)(*rng);
    for (int i = 0; i < n; ++i)
      seen.insert(std::uniform_int_distribution<int32_t>(0, h.cells - 1)(*rng));
    h.v.emplace_back(seen.begin(), seen.end());
  }
  return h;
}

/// The search as the simulator ran it before the session: decide over the travel times with
/// the views taken blacklisted, the camera tilted as the last view left it, then the sensor's
/// cells explored and the misses counted. `sensor` drops some cells of V's rows.
std::vector<int64_t> referenceSearch(const Bundle& b, Pose2 pose, Policy policy,
                                     const std::function<std::vector<int32_t>(int64_t)>& sensor) {
  SearchState s(b);
  DecideOptions d;
  std::vector<uint8_t> misses;
  std::vector<int64_t> views;
  RobotOptions r;
  for (int step = 0; step < 1000; ++step) {
    const TravelTimes tt = travelTimes(b, pose);
    const Decision dec = decide(b, s, tt, pose, policy, r, d);
    if (dec.viewpoint < 0) break;
    views.push_back(dec.viewpoint);
    d.blacklist.push_back(dec.viewpoint);
    const int64_t p = dec.viewpoint / b.orientations;
    pose = {b.positions[p][0], b.positions[p][1], b.yaw_rad[dec.viewpoint % b.orientations]};
    d.camera_tilt_rad = b.tilt_rad[dec.viewpoint % b.orientations];
    for (const int32_t c : sensor(dec.viewpoint)) s.explore(c);
    giveUpMissed(b, &s, dec.viewpoint, &misses, 3);
  }
  return views;
}

std::vector<int64_t> sessionSearch(SearchSession* session, Pose2 pose,
                                   const std::function<std::vector<int32_t>(int64_t)>& sensor) {
  std::vector<int64_t> views;
  for (int step = 0; step < 1000; ++step) {
    const Plan plan = session->next(pose);
    if (plan.done()) break;
    views.push_back(plan.decision.viewpoint);
    pose = plan.view;
    session->taken(plan.decision.viewpoint, sensor(plan.decision.viewpoint));
  }
  return views;
}

TEST(Session, AWholeSearchIsTheSearchsPartsDrivenByHand) {
  std::mt19937 rng(5);
  int searches = 0;
  for (int round = 0; round < 3; ++round) {
    const HandBundle h = randomBundle(&rng);
    const Bundle b = Bundle::load(h.write(test::scratchDir() / ("s" + std::to_string(round))));
    // A sensor that misses every third cell of what V promised (so cells are given up).
    auto lossy = [&](int64_t v) {
      std::vector<int32_t> row = b.visibility().row(v), out;
      for (size_t i = 0; i < row.size(); ++i)
        if ((row[i] + v) % 3 != 0) out.push_back(row[i]);
      return out;
    };
    auto ideal = [&](int64_t v) { return b.visibility().row(v); };
    for (const Policy p : {Policy::kViewpointTime, Policy::kViewpointOnly, Policy::kFrontier,
                           Policy::kFrontierClusters}) {
      const Pose2 start{b.positions[0][0], b.positions[0][1], 0.3};
      SessionOptions o;
      o.policy = p;
      SearchSession session(b, o);
      const auto mine = sessionSearch(&session, start, lossy);
      EXPECT_EQ(mine, referenceSearch(b, start, p, lossy)) << policyName(p);
      EXPECT_EQ(session.views(), mine);
      EXPECT_FALSE(mine.empty());
      session.reset();
      EXPECT_EQ(session.search().exploredCount(), 0);
      EXPECT_TRUE(session.views().empty());
      EXPECT_EQ(sessionSearch(&session, start, ideal), referenceSearch(b, start, p, ideal))
          << policyName(p);
      ++searches;
    }
  }
  EXPECT_EQ(searches, 12);
}

TEST(Session, TakenRecordsTheViewTheTiltAndTheMisses) {
  // Two positions, each with a level and a tilted orientation; cell 0 seen by view 0 only.
  HandBundle h{2, 1, 2, {".."}};
  h.tilts_deg = {0, -20};
  h.cells = 3;
  h.v = {{0, 1}, {1}, {2}, {2}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "t"));
  SessionOptions o;
  o.give_up_after = 1;
  SearchSession s(b, o);
  const ViewTaken t = s.taken(1, std::vector<int32_t>{});  // showed nothing it promised
  EXPECT_EQ(t.given_up, std::vector<int32_t>{1});          // given up at once (give_up_after 1)
  EXPECT_TRUE(t.new_cells.empty());
  EXPECT_NEAR(s.cameraTilt(), -20 * M_PI / 180, 1e-6);
  EXPECT_EQ(s.views(), std::vector<int64_t>{1});
  EXPECT_EQ(s.givenUp(), std::vector<int32_t>{1});
  const ViewTaken u = s.taken(0);                   // the ideal sensor
  EXPECT_EQ(u.new_cells, std::vector<int32_t>{0});  // cell 1 was explored (given up) already
  EXPECT_EQ(s.excluded(), (std::vector<int64_t>{1, 0}));
  EXPECT_EQ(s.explore(std::vector<int32_t>{2, 2}), 1);
  EXPECT_EQ(s.coverage(), 1.0);
  EXPECT_EQ(s.next({0.5, 0.5, 0}).decision.why_none, NoneReason::kAllExplored);
}

/// The refusal's text, or "" when the call went through.
template <typename F>
std::string sessionRefusal(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Session, RefusesWhatIsNotTheBundlesOrOutOfRange) {
  HandBundle h{3, 1, 1, {"..."}};
  h.cells = 2;
  h.v = {{0}, {1}, {}};
  const Bundle b = Bundle::load(h.write(test::scratchDir() / "r"));
  SearchSession s(b);
  EXPECT_NE(sessionRefusal([&] { s.blacklist(3); }).find("blacklist 3: not a viewpoint of"),
            std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.blacklist(-1); }).find("(0 to 2)"), std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.setCameraTilt(M_PI); }).find("camera_tilt_deg 180"),
            std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.setCameraTilt(NAN); }).find("[-90, 90]"), std::string::npos);
  EXPECT_NE(sessionRefusal([&] {
              s.setRegion({{0, 0}, {1, 1}});
            }).find("2 corners; at least 3 are needed"),
            std::string::npos);
  EXPECT_NE(sessionRefusal([&] {
              s.setRegion({{0, 0}, {1, 1}, {NAN, 0}});
            }).find("not finite"),
            std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.taken(7); }).find("viewpoint"), std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.taken(0, std::vector<int32_t>{5}); }).find("container cell 5"),
            std::string::npos);
  EXPECT_NE(sessionRefusal([&] { s.explore(std::vector<int32_t>{-1}); }).find("(0 to 1)"),
            std::string::npos);
  SessionOptions bad;
  bad.give_up_after = 0;
  EXPECT_NE(sessionRefusal([&] { SearchSession x(b, bad); }).find("give_up_after 0"),
            std::string::npos);
  bad = {};
  bad.robot.v_lin_mps = -1;
  EXPECT_NE(sessionRefusal([&] { SearchSession x(b, bad); }).find("robot:"), std::string::npos);
  // Nothing refused changed the session.
  EXPECT_TRUE(s.failed().empty());
  EXPECT_TRUE(s.views().empty());
  EXPECT_EQ(s.cameraTilt(), 0);
  EXPECT_TRUE(s.region().empty());
  // A region without a viewpoint inside: next() says so; plan() calls the robot boxed in.
  s.setRegion({{10, 10}, {11, 10}, {11, 11}});
  EXPECT_EQ(s.next({0.5, 0.5, 0}).decision.why_none, NoneReason::kNoViewpointReachable);
  EXPECT_NE(sessionRefusal([&] {
              s.plan({0.5, 0.5, 0});
            }).find("no viewpoint is reachable"),
            std::string::npos);
}

TEST(Session, AStateRestoredGoesOnAsTheSearchWouldHave) {
  std::mt19937 rng(9);
  const HandBundle h = randomBundle(&rng);
  const fs::path dir = test::scratchDir();  // (each call empties it)
  const Bundle b = Bundle::load(h.write(dir / "state"));
  auto lossy = [&](int64_t v) {
    std::vector<int32_t> row = b.visibility().row(v);
    if (!row.empty()) row.pop_back();
    return row;
  };
  SearchSession whole(b);
  const Pose2 start{b.positions[0][0], b.positions[0][1], 0};
  const std::vector<int64_t> all = sessionSearch(&whole, start, lossy);
  ASSERT_GT(all.size(), 6u);

  // Four views, a failed goal and a region, then the state through its file form.
  SearchSession first(b);
  first.setRegion({{-1, -1}, {100, -1}, {100, 100}, {-1, 100}});
  Pose2 pose = start;
  for (int i = 0; i < 4; ++i) {
    const Plan p = first.next(pose);
    pose = p.view;
    first.taken(p.decision.viewpoint, lossy(p.decision.viewpoint));
  }
  EXPECT_EQ(std::vector<int64_t>(all.begin(), all.begin() + 4), first.views());
  const SessionState saved = SessionState::fromJson(first.state().toJson());
  SearchSession resumed(b);
  resumed.restore(saved);
  EXPECT_EQ(resumed.views(), first.views());
  EXPECT_EQ(resumed.search().exploredMask(), first.search().exploredMask());
  EXPECT_EQ(resumed.region(), first.region());
  EXPECT_EQ(resumed.cameraTilt(), first.cameraTilt());
  // The rest of the search is the one the whole session took: no view repeated, none skipped.
  sessionSearch(&resumed, pose, lossy);
  EXPECT_EQ(resumed.views(), all);

  // Another bundle's state, or a damaged one, is refused and changes nothing.
  HandBundle other = h;
  other.cells = 199;
  for (auto& row : other.v) row.erase(std::remove(row.begin(), row.end(), 199), row.end());
  const Bundle ob = Bundle::load(other.write(dir / "other"));
  SearchSession o(ob);
  EXPECT_NE(sessionRefusal([&] { o.restore(saved); }).find("another bundle"), std::string::npos);
  EXPECT_EQ(o.search().exploredCount(), 0);
  SessionState damaged = saved;
  damaged.views.push_back(b.viewpoints());
  SearchSession d(b);
  const std::string why = sessionRefusal([&] { d.restore(damaged); });
  EXPECT_NE(why.find("out of range"), std::string::npos) << why;
  EXPECT_TRUE(d.views().empty());
  EXPECT_NE(
      sessionRefusal([&] { SessionState::fromJson("{\"format\": 3}"); }).find("session state"),
      std::string::npos);
  EXPECT_NE(sessionRefusal([&] { SessionState::fromJson("[1,"); }).find("not valid JSON"),
            std::string::npos);
}

}  // namespace
}  // namespace vantage
