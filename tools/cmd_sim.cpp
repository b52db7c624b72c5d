// vantage plan (one next-best-view decision), vantage sim (one search episode) and
// vantage experiment (the paper's §6.1 comparison over every world, start and policy).
#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "commands.h"
#include "vantage/config/catalog.h"
#include "vantage/config/config.h"
#include "vantage/config/explored_mask.h"
#include "vantage/config/semantics.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/plan.h"
#include "vantage/runtime/session.h"
#include "vantage/sim/evaluate.h"
#include "vantage/sim/find_search.h"
#include "vantage/sim/rendered_sensor.h"
#include "vantage/sim/sim.h"

namespace vantage::cli {

namespace fs = std::filesystem;

namespace {

struct PlanArgs {
  std::string bundle, pose, explored, write_explored, policy = "viewpoint_time", map, region, robot;
  double camera_tilt_deg = 0.0;
  std::vector<int64_t> blacklist;
  bool force = false;
  PriorArgs prior;
};

/// The motion of --robot (defaults when none), with a warning when the bundle was baked for
/// another robot: its camera is the one the bundle's V assumed.
RobotOptions robotFor(const std::string& robot, const Bundle& b,
                      std::optional<RobotProfile>* profile) {
  if (robot.empty()) return RobotOptions{};
  profile->emplace(loadRobotProfile(robot));
  if (const std::string w = otherRobotWarning(b, (*profile)->name); !w.empty())
    std::cerr << "[vantage] warning: " << forCommandLine(Error(w, {"robot_profile"})) << "\n";
  return (*profile)->motion;
}

int runPlan(const PlanArgs& a) {
  const Pose2 pose = parsePoseArg(a.pose, "--pose", false);
  BundleLoadOptions lo;
  lo.expected_map = a.map;
  const Bundle b = Bundle::load(a.bundle, lo);
  config::checkMaskOutput(a.write_explored, b, a.force, a.explored);
  std::optional<RobotProfile> profile;
  SessionOptions so;
  so.policy = parsePolicy(a.policy);
  so.robot = robotFor(a.robot, b, &profile);
  so.prior = priorFor(b, a.prior);
  SearchSession session(b, so);
  if (!a.explored.empty()) session.setExploredMask(config::readExploredMask(a.explored, b));
  for (const int64_t v : a.blacklist) session.blacklist(v);
  session.setCameraTilt(a.camera_tilt_deg * M_PI / 180.0);
  if (!a.region.empty()) session.setRegion(parsePolygonArg(a.region, "--region"));
  const Plan plan = session.plan(pose);
  nlohmann::json j = planToJson(plan, session);
  if (profile) j["robot"] = config::toJson(*profile);
  if (!plan.done() && !a.write_explored.empty()) {
    session.taken(plan.decision.viewpoint);  // the ideal sensor: the view's cells become explored
    AtomicOutputs outs(true);                // checked by checkMaskOutput
    config::stageExploredMask(&outs, a.write_explored, b, session.search().exploredMask(),
                              outputRecord());
    outs.commit();
    j["wrote_explored"] = a.write_explored;
  }
  std::cout << dumpJson(j) << "\n";
  return 0;
}

/// The options of a search with recognition in the loop, shared by sim and experiment.
struct FindArgs {
  std::string find, models, catalog, objects_dir;
  int distractors = 3, frames_per_view = 3;
};

void addFindOptions(CLI::App* c, FindArgs* f, const std::string& find_help) {
  c->add_option("--find", f->find, find_help);
  c->add_option("--models", f->models, "model store for --find (vantage train)");
  c->add_option("--distractors", f->distractors, "objects of other classes placed (default 3)");
  c->add_option("--frames-per-view", f->frames_per_view,
                "frames merged per pixel at each view before recognition (default 3; 1: one)");
  c->add_option("--catalog", f->catalog, "object catalogue (default maps/objects.yaml)");
  c->add_option("--objects-dir", f->objects_dir, "folder of the object meshes");
}

struct ExperimentArgs {
  std::string out = "out/experiment", shared = "../shared/data";
  std::vector<std::string> worlds;
  int placements = 500;
  uint64_t seed = 1;
  bool quiet = false;
  std::string sensor = "ideal", noise = "auto", robot;
  FindArgs f;  ///< recognition in the loop (--find)
  int find_placements = 12;
  int starts = 20;  ///< stratified starts per world for the expected-time comparison
  PriorArgs prior;
  std::vector<std::string> bundles;   ///< baked already (real OctoMaps): the find-time comparison
  std::vector<std::string> policies;  ///< the explore and --find tables' policies (all when empty)
};

/// The noise of a rendered sensor: "auto" is none, or nguyen2012 when recognition runs (the
/// model store was trained with it).
std::string noiseFor(const std::string& noise, bool recognising) {
  return noise != "auto" ? noise : recognising ? "nguyen2012" : "none";
}

sim::FindOptions findOptions(const std::string& cls, int distractors, int frames) {
  if (distractors < 0 || distractors > 50) throw Error("--distractors must be in 0..50");
  if (frames < 1 || frames > 30) throw Error("--frames-per-view must be in 1..30");
  sim::FindOptions fo;
  fo.target_class = cls;
  fo.distractors = distractors;
  fo.frames_per_view = frames;
  return fo;
}

/// One world of `experiment --find`: placements × policies, each a search with recognition in
/// the loop, beside the ideal sensor's first sight of the same cell.
/// One policy's searches with recognition in the loop on one world, added up.
struct FindSums {
  int n = 0, found = 0, false_stops = 0, both = 0;
  double t_found = 0, t_ideal_all = 0, t_rec_both = 0, t_ideal_both = 0;
  int64_t views = 0, visible = 0, misses = 0, candidates = 0;
  int64_t far = 0, unsegmented = 0, misclassified = 0;
  double recog_s = 0;

  void add(const sim::FindTrial& t) {
    ++n;
    const bool ok = t.result.stopped && t.result.correct;
    found += ok;
    false_stops += t.result.stopped && !t.result.correct;
    if (ok) t_found += t.episode.time_s;
    if (std::isfinite(t.ideal_find_s)) t_ideal_all += t.ideal_find_s;
    if (ok && std::isfinite(t.ideal_find_s)) {
      ++both;
      t_rec_both += t.episode.time_s;
      t_ideal_both += t.ideal_find_s;
    }
    views += t.result.views;
    visible += t.result.views_target_visible;
    misses += t.result.misses;
    candidates += t.result.candidates;
    recog_s += t.result.recognition_s;
    far += t.result.missed_beyond_range;
    unsegmented += t.result.missed_unsegmented;
    for (const auto& [cls, k] : t.result.missed_as) misclassified += k;
  }

  /// Its row of results_find.md.
  void row(std::ostream& md, const std::string& name, Policy p) const {
    auto pct = [&](int k) { return n ? 100.0 * k / n : 0.0; };
    md << "| " << name << " | " << policyName(p) << " | " << std::fixed << std::setprecision(0)
       << pct(found) << "% | " << pct(false_stops) << "% | " << pct(n - found - false_stops)
       << "% | " << (both ? t_rec_both / both : NAN) << " | " << (both ? t_ideal_both / both : NAN)
       << " | " << std::setprecision(1) << (n ? double(views) / n : 0) << " | "
       << (n ? double(misses) / n : 0) << " | "
       << (visible ? 100.0 * (visible - misses) / visible : NAN) << "% | " << std::setprecision(0)
       << far << " / " << unsegmented << " / " << misclassified << " | "
       << (views ? 1000 * recog_s / views : 0) << " ms |\n";
  }
};

void findExperimentWorld(const std::string& name, const Bundle& b, const World& w,
                         const std::vector<std::pair<std::string, Pose2>>& starts,
                         const std::vector<Policy>& policies, const ModelStore& store,
                         const ObjectCatalog& catalog, const Semantics& sem,
                         const RenderOptions& ro, const sim::FindOptions& fo,
                         const ExperimentArgs& a, std::ostream& md, std::ostream& csv,
                         const fs::path& plots) {
  const RobotOptions robot = a.robot.empty() ? RobotOptions{} : loadRobotProfile(a.robot).motion;
  std::map<std::pair<size_t, Policy>, sim::Episode> ideal;
  for (size_t si = 0; si < starts.size(); ++si)
    for (Policy p : policies) ideal[{si, p}] = sim::runEpisode(b, starts[si].second, p, robot);
  std::map<Policy, FindSums> sums;
  for (int i = 0; i < a.find_placements; ++i) {
    const sim::FindScene scene =
        sim::placeFindScene(b, w, catalog, sem, fo, mixSeed(a.seed, static_cast<uint64_t>(i)));
    const size_t si = static_cast<size_t>(i) % starts.size();
    for (Policy p : policies) {
      const sim::FindTrial t =
          sim::runFindTrial(b, scene, store, starts[si].second, p, robot, ro, fo, ideal[{si, p}]);
      sums[p].add(t);
      const bool found = t.result.stopped && t.result.correct;
      csv << name << "," << i << "," << starts[si].first << "," << policyName(p) << ","
          << scene.objects.front().name << "," << scene.objects.front().x_m << ","
          << scene.objects.front().y_m << "," << scene.objects.size() - 1 << ","
          << (found              ? "found"
              : t.result.stopped ? "false_stop"
                                 : "not_found")
          << "," << t.episode.time_s << "," << t.ideal_find_s << "," << t.result.views << ","
          << t.result.views_target_visible << "," << t.result.misses << "," << t.result.candidates
          << ",\"" << t.episode.end_reason << "\"\n";
      if (!a.quiet)
        std::cerr << "[vantage] experiment --find: " << name << " placement " << i + 1 << "/"
                  << a.find_placements << " " << policyName(p) << ": " << t.episode.end_reason
                  << " after " << std::fixed << std::setprecision(0) << t.episode.time_s << " s\n";
    }
  }
  std::vector<std::vector<double>> bars;
  std::vector<std::string> groups;
  for (Policy p : policies) {
    const FindSums& s = sums[p];
    s.row(md, name, p);
    groups.push_back(policyName(p));
    bars.push_back({s.both ? s.t_rec_both / s.both : NAN, s.both ? s.t_ideal_both / s.both : NAN});
  }
  sim::plotBars(name + ": time to find the " + fo.target_class + " (searches that found it)",
                groups, {"recognition in the loop", "ideal sensor"}, bars, "seconds",
                (plots / (name + "_find_" + fo.target_class + ".png")).string());
}

/// Mean and median of first-seen times over random object placements (uniform over cells).
std::array<double, 3> findTimes(const sim::Episode& e, const std::vector<int64_t>& placements) {
  std::vector<double> t;
  int found = 0;
  for (int64_t c : placements) {
    const double s = e.first_seen_s[c];
    if (std::isfinite(s)) {
      t.push_back(s);
      ++found;
    }
  }
  if (t.empty()) return {NAN, NAN, 0};
  std::sort(t.begin(), t.end());
  return {std::accumulate(t.begin(), t.end(), 0.0) / t.size(), t[t.size() / 2],
          static_cast<double>(found) / placements.size()};
}

/// The experiment's worlds (name, file): the built-in ones, the shared Gazebo worlds that are
/// present, restricted to --worlds when given.
std::vector<std::pair<std::string, std::string>> experimentWorlds(const ExperimentArgs& a,
                                                                  const fs::path& maps_dir) {
  std::vector<std::pair<std::string, std::string>> worlds;
  for (const char* n : {"office", "lab", "meeting_rooms", "apartment", "library", "cafeteria"})
    worlds.emplace_back(n, (maps_dir / (std::string(n) + ".yaml")).string());
  for (const auto& [n, rel] : {std::pair<const char*, const char*>{
                                   "small_house", "env_small_house/worlds/small_house.world"},
                               {"cafe", "env_cafe/worlds/cafe.world"}}) {
    const fs::path p = fs::path(a.shared) / rel;
    if (fs::exists(p))
      worlds.emplace_back(n, p.string());
    else
      std::cerr << "[vantage] " << p.string() << " not found: world " << n << " skipped\n";
  }
  if (!a.worlds.empty()) {
    std::vector<std::pair<std::string, std::string>> keep;
    for (const auto& w : worlds)
      if (std::find(a.worlds.begin(), a.worlds.end(), w.first) != a.worlds.end()) keep.push_back(w);
    worlds = keep;
  }
  return worlds;
}

/// The render options of a --sensor rendered run.
RenderOptions renderedSensorOptions(const std::string& noise, uint64_t seed) {
  RenderOptions ro;
  ro.noise.model = parseNoiseModel(noise);
  ro.noise.quantization.enabled = ro.noise.model != NoiseModel::kNone;
  ro.noise.seed = seed;
  return ro;
}

/// A world mapped and baked as the user would (the same library calls as vantage map / bake),
/// into out/maps and out/bundles.
fs::path mapAndBakeWorld(const std::string& name, const World& w,
                         const std::optional<RobotProfile>& profile, const Semantics& sem,
                         const fs::path& out, const fs::path& maps_dir) {
  MapOptions mo;
  if (profile) config::applyRobotProfile(*profile, &mo);
  const MapResult m = buildMap(w, mo);
  const fs::path bt = out / "maps" / (name + ".bt");
  writeOctoMap(*m.tree, bt, true);
  const VoxelMap vm = VoxelMap::fromOcTree(*m.tree);
  BakeOptions bo;
  if (profile) config::applyRobotProfile(*profile, &bo);
  for (const auto& [sn, p] : w.start_poses) bo.start_positions_m.push_back({p.x_m, p.y_m});
  const BakeResult br = bake(vm, sem, bo);
  const fs::path bdir = out / "bundles" / name;
  const std::string sem_path = (maps_dir / "semantics.yaml").string();
  writeBundle(bdir, br, bo, bundle::provenanceFor(bt, sem_path, commandLine(), VANTAGE_VERSION),
              true, Bundle::readBack);
  return bdir;
}

/// The ideal or rendered experiment on one world: every policy from every start, the rows of
/// results.md and results.csv, the path and bar plots.
void exploreWorld(const std::string& name, const Bundle& b, const World& w,
                  const std::vector<std::pair<std::string, Pose2>>& starts,
                  const std::vector<Policy>& policies, const std::vector<std::string>& series,
                  const RobotOptions& robot, const RenderOptions& ro, const ExperimentArgs& a,
                  std::ostream& md, std::ostream& csv) {
  const fs::path out(a.out);
  std::mt19937_64 rng(a.seed);
  std::uniform_int_distribution<int64_t> cell(0, b.cells() - 1);
  std::vector<int64_t> placements(static_cast<size_t>(a.placements));
  for (auto& c : placements) c = cell(rng);
  std::vector<std::vector<double>> explore_bars, find_bars;
  std::vector<std::string> start_names;
  std::unique_ptr<sim::RenderedSensor> rendered;
  if (a.sensor == "rendered") rendered = std::make_unique<sim::RenderedSensor>(b, w, ro);
  for (const auto& [sn, sp] : starts) {
    std::vector<sim::Episode> eps;
    for (Policy p : policies)
      eps.push_back(
          sim::runEpisode(b, sp, p, robot, 5000, rendered ? rendered->sensor() : sim::Sensor{}));
    std::vector<double> ex, fi;
    md << "| " << name << " | " << sn << " | " << std::fixed << std::setprecision(0)
       << 100 * b.coverageCeiling() << "% |";
    for (const auto& e : eps)
      md << " " << std::fixed << std::setprecision(0) << e.time_s << " (" << std::setprecision(0)
         << 100 * e.coverage << "%) |";
    for (const auto& e : eps) {
      const auto f = findTimes(e, placements);
      md << " " << std::setprecision(0) << f[0] << " |";
      csv << name << "," << sn << "," << sp.x_m << "," << sp.y_m << "," << e.policy << ","
          << e.steps.size() << "," << e.time_s << "," << e.path_m << "," << e.coverage << ","
          << b.coverageCeiling() << "," << f[0] << "," << f[1] << "," << f[2] << "," << e.given_up
          << ",\"" << e.end_reason << "\"\n";
      ex.push_back(e.time_s);
      fi.push_back(f[0]);
    }
    md << "\n";
    explore_bars.push_back(ex);
    find_bars.push_back(fi);
    start_names.push_back(sn);
    std::vector<const sim::Episode*> plotted;
    for (const auto& e : eps) plotted.push_back(&e);
    sim::plotPaths(b, plotted, name + " from " + sn,
                   (out / "plots" / (name + "_paths_" + sn + ".png")).string());
  }
  sim::plotBars(name + ": time to explore all container area", start_names, series, explore_bars,
                "seconds", (out / "plots" / (name + "_explore.png")).string());
  sim::plotBars(name + ": mean time to find an object", start_names, series, find_bars, "seconds",
                (out / "plots" / (name + "_find.png")).string());
}

/// The expected time to find (issue 31), exact under the prior with the ideal sensor: the named
/// starts and a.starts stratified ones, expected_time against viewpoint_time and
/// frontier_clusters paired per start (ratios with a bootstrap 95% interval over starts), each
/// against the clairvoyant bound; rows of find_time.csv, a line of find_time.md and the
/// P(found by t) plot.
void findTimeWorld(const std::string& name, const Bundle& b,
                   const std::vector<std::pair<std::string, Pose2>>& named,
                   const RobotOptions& robot, const ExperimentArgs& a, std::ostream& md,
                   std::ostream& csv) {
  Prior prior = priorFor(b, a.prior);
  if (prior.mass.empty()) prior = bundlePrior(b);
  std::vector<std::pair<std::string, Pose2>> starts = named;
  const auto spread = sim::stratifiedStarts(b, named.front().second, a.starts, a.seed);
  for (size_t k = 0; k < spread.size(); ++k)
    starts.emplace_back("S" + std::to_string(k + 1), spread[k]);
  const std::vector<Policy> policies = {Policy::kExpectedTime, Policy::kViewpointTime,
                                        Policy::kFrontierClusters};
  std::vector<std::vector<double>> expected(policies.size()), over_oracle(policies.size());
  std::vector<std::vector<std::vector<double>>> firsts(policies.size());
  std::vector<double> vs_time, vs_clusters, vs_best;
  double longest = 0;
  for (size_t si = 0; si < starts.size(); ++si) {
    const auto& [sn, sp] = starts[si];
    const sim::FindStats bound = sim::findStats(sim::clairvoyantTimes(b, sp, robot), prior.mass);
    std::vector<double> e_of(policies.size());
    for (size_t pi = 0; pi < policies.size(); ++pi) {
      SessionOptions so;
      so.policy = policies[pi];
      so.robot = robot;
      so.prior = prior;
      const sim::Episode e = sim::runEpisode(b, sp, so);
      const sim::FindStats f = sim::findStats(e.first_seen_s, prior.mass);
      e_of[pi] = f.expected_s;
      expected[pi].push_back(f.expected_s);
      over_oracle[pi].push_back(bound.expected_s > 0 ? f.expected_s / bound.expected_s : NAN);
      longest = std::max(longest, e.time_s);
      firsts[pi].push_back(e.first_seen_s);
      csv << name << "," << sn << "," << sp.x_m << "," << sp.y_m << "," << sp.yaw_rad << ","
          << e.policy << "," << e.steps.size() << "," << e.time_s << "," << f.expected_s << ","
          << f.median_s << "," << f.p90_s << "," << f.found_within_horizon << "," << f.unseen_mass
          << "," << bound.expected_s << "\n";
    }
    vs_time.push_back(e_of[0] / e_of[1]);
    vs_clusters.push_back(e_of[0] / e_of[2]);
    vs_best.push_back(e_of[0] / std::min(e_of[1], e_of[2]));
    if (!a.quiet)
      std::cerr << "[vantage] experiment: " << name << " find time, start " << si + 1 << "/"
                << starts.size() << "\r" << std::flush;
  }
  if (!a.quiet) std::cerr << "\n";
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / std::max<size_t>(1, v.size());
  };
  const auto ci = [&](const std::vector<double>& v) {
    const auto m = sim::bootstrapMean(v, a.seed);
    std::ostringstream o;
    o << std::fixed << std::setprecision(3) << m[0] << " [" << m[1] << ", " << m[2] << "]";
    return o.str();
  };
  md << "| " << name << " | " << starts.size() << " | " << std::fixed << std::setprecision(1);
  for (size_t pi = 0; pi < policies.size(); ++pi) md << mean(expected[pi]) << " | ";
  md << std::setprecision(2);
  for (size_t pi = 0; pi < policies.size(); ++pi) md << mean(over_oracle[pi]) << " | ";
  md << ci(vs_time) << " | " << ci(vs_clusters) << " | " << ci(vs_best) << " |\n";
  // P(found by t), averaged over the starts.
  std::vector<double> t(121);
  for (size_t k = 0; k < t.size(); ++k) t[k] = std::max(1.0, longest) * k / (t.size() - 1);
  std::vector<std::pair<std::string, std::vector<double>>> curves;
  for (size_t pi = 0; pi < policies.size(); ++pi) {
    std::vector<double> avg(t.size(), 0.0);
    for (const auto& first : firsts[pi]) {
      const auto c = sim::findCurve(first, prior.mass, t);
      for (size_t k = 0; k < t.size(); ++k) avg[k] += c[k] / firsts[pi].size();
    }
    curves.emplace_back(policyName(policies[pi]), avg);
  }
  sim::plotFindCurves(
      name + ": P(found by t), mean over " + std::to_string(starts.size()) + " starts", t, curves,
      (fs::path(a.out) / "plots" / (name + "_find_curve.png")).string());
}

constexpr const char* kFindTimeCsvHeader =
    "world,start,x_m,y_m,yaw_rad,policy,views,explore_time_s,expected_time_to_find_s,"
    "median_time_to_find_s,p90_time_to_find_s,found_within_600_s,unseen_prior_mass,"
    "oracle_expected_time_to_find_s\n";

constexpr const char* kFindTimeHeader =
    "| world | starts | expected_time E[T] s | viewpoint_time E[T] s | frontier_clusters E[T] s "
    "| expected_time E/E_oracle | viewpoint_time E/E_oracle | frontier_clusters E/E_oracle "
    "| expected_time / viewpoint_time (mean ratio [95% CI]) | expected_time / frontier_clusters "
    "| expected_time / the better of the two |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|\n";

constexpr const char* kFindTableHeader =
    "| world | policy | found | false stops | not found | time to find s (recognition) "
    "| time to find s (ideal, same searches) | views | misses per search | "
    "recognised when visible | misses: beyond the trained range / not segmented / "
    "taken for another class | recognition per view |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|\n";

/// results.md's table head: per policy its time to explore and its mean time to find.
std::string exploreTableHeader(const std::vector<std::string>& series) {
  std::ostringstream md;
  md << "| world | start | coverage ceiling |";
  for (const auto& n : series) md << " " << n << " explore s |";
  for (const auto& n : series) md << " " << n << " find s |";
  md << "\n|---|---|---|";
  for (size_t k = 0; k < 2 * series.size(); ++k) md << "---|";
  md << "\n";
  return md.str();
}

/// results_find.md: what the searches with recognition in the loop were, then their table.
void writeFindSummary(const ExperimentArgs& a, const RenderOptions& ro, const ModelStore& store,
                      const std::string& table) {
  const fs::path out(a.out);
  std::ofstream(out / "results_find.md")
      << "Searches for a " << a.f.find << " with recognition in the loop: rendered frames (noise "
      << noiseModelName(ro.noise.model)
      << "), observe, segmentation + VFH + K-NN (K = " << store.info().k << ", " << a.f.models
      << ") on " << a.f.frames_per_view << " frames merged per pixel at each view; "
      << a.find_placements << " placements per world (the "
      << "target and " << a.f.distractors << " distractors on random container cells, seed "
      << a.seed << "), starts in turn. Time to find: mean over the searches that found it, "
      << "next to the ideal sensor's first sight of the same cell under the same policy.\n\n"
      << table;
  std::cout << table << "wrote " << (out / "results_find.csv").string()
            << ", results_find.md and plots/\n";
}

/// results.md: the robot, the sensor and what explore and find mean, then the table.
void writeExploreSummary(const ExperimentArgs& a, const std::optional<RobotProfile>& profile,
                         const RenderOptions& ro, const std::string& table) {
  const fs::path out(a.out);
  std::ofstream(out / "results.md")
      << "Robot: "
      << (profile ? profile->name + " (" + profile->file + ")" : std::string("defaults"))
      << ". Sensor: " << a.sensor
      << (a.sensor == "rendered" ? std::string(" (noise ") + noiseModelName(ro.noise.model) + ")"
                                 : std::string(" (each view explores its row of V)"))
      << ". Explore: time until nothing reachable adds area (final coverage of the container "
         "area; the coverage ceiling is the share any reachable view sees, from the bake); "
         "find: mean over "
      << a.placements << " random object cells (seed " << a.seed << ").\n\n"
      << table;
  std::cout << table << "wrote " << (out / "results.csv").string() << ", results.md and plots/\n";
}

int runExperiment(const ExperimentArgs& a) {
  if (a.sensor != "ideal" && a.sensor != "rendered")
    throw Error("--sensor must be ideal (the bake's V) or rendered (depth frames + observe)");
  const bool finding = !a.f.find.empty();
  if (finding && a.f.models.empty())
    throw Error("--find " + a.f.find + " needs --models (a store from vantage train)");
  if (!finding && !a.f.models.empty()) throw Error("--models is for --find CLASS");
  if (a.find_placements < 1 || a.find_placements > 100000)
    throw Error("--find-placements must be in 1..100000");
  const RenderOptions ro = renderedSensorOptions(noiseFor(a.noise, finding), a.seed);
  const sim::FindOptions fo = findOptions(a.f.find, a.f.distractors, a.f.frames_per_view);
  std::optional<ModelStore> store;
  std::optional<ObjectCatalog> catalog;
  if (finding) {
    store.emplace(ModelStore::load(a.f.models));
    store->classIndex(a.f.find);  // an unknown class fails before any bake
    catalog.emplace(config::loadCatalog(a.f.catalog, a.f.objects_dir));
  }
  std::ostringstream find_md;
  find_md << kFindTableHeader;
  const fs::path out(a.out);
  const fs::path maps_dir = fs::path(VANTAGE_SOURCE_DIR) / "maps";
  const auto worlds = a.bundles.empty() || !a.worlds.empty()
                          ? experimentWorlds(a, maps_dir)
                          : std::vector<std::pair<std::string, std::string>>{};
  if (!a.bundles.empty() && (finding || a.sensor != "ideal" || a.starts < 1))
    throw Error(
        "--bundles compares the expected time to find: the ideal sensor, --starts >= 1, "
        "no --find");
  if (!worlds.empty()) {
    fs::create_directories(out / "maps");
    fs::create_directories(out / "bundles");
  }
  fs::create_directories(out / "plots");
  const Semantics sem = config::readSemantics((maps_dir / "semantics.yaml").string());
  std::optional<RobotProfile> profile;
  if (!a.robot.empty()) profile = loadRobotProfile(a.robot);
  const RobotOptions robot = profile ? profile->motion : RobotOptions{};
  std::ofstream find_csv;
  std::ofstream csv;
  std::ofstream find_time_csv;
  std::ostringstream find_time_md;
  if (!finding && !worlds.empty()) csv.open(out / "results.csv");
  csv << "world,start,start_x_m,start_y_m,policy,views,explore_time_s,path_m,coverage,"
         "coverage_ceiling,"
         "mean_find_s,median_find_s,found_fraction,given_up_cells,end_reason\n";
  std::ostringstream md;
  std::vector<Policy> policies = {Policy::kViewpointTime, Policy::kViewpointOnly, Policy::kFrontier,
                                  Policy::kFrontierClusters, Policy::kExpectedTime};
  if (!a.policies.empty()) {
    policies.clear();
    for (const std::string& n : a.policies) policies.push_back(parsePolicy(n));
  }
  std::vector<std::string> series;
  for (Policy p : policies) series.push_back(policyName(p));
  md << exploreTableHeader(series);
  for (const auto& [name, path] : worlds) {
    const auto t0 = std::chrono::steady_clock::now();
    const World w = loadWorld(path);
    const fs::path bdir = mapAndBakeWorld(name, w, profile, sem, out, maps_dir);
    BundleLoadOptions lo;
    lo.verify_hashes = false;
    const Bundle b = Bundle::load(bdir, lo);
    std::vector<std::pair<std::string, Pose2>> starts;
    for (const auto& [sn, p] : w.start_poses) starts.emplace_back(sn, p);
    if (starts.empty()) starts = sim::farApartStarts(b);
    if (finding) {
      if (!find_csv.is_open()) {
        find_csv.open(out / "results_find.csv");
        find_csv << "world,placement,start,policy,target,target_x_m,target_y_m,distractors,"
                    "outcome,time_s,ideal_find_s,views,views_target_visible,misses,candidates,"
                    "end_reason\n";
      }
      findExperimentWorld(name, b, w, starts, policies, *store, *catalog, sem, ro, fo, a, find_md,
                          find_csv, out / "plots");
      continue;
    }
    exploreWorld(name, b, w, starts, policies, series, robot, ro, a, md, csv);
    if (a.starts > 0 && a.sensor == "ideal") {
      if (!find_time_csv.is_open()) {
        find_time_csv.open(out / "find_time.csv");
        find_time_csv << kFindTimeCsvHeader;
        find_time_md << kFindTimeHeader;
      }
      findTimeWorld(name, b, starts, robot, a, find_time_md, find_time_csv);
    }
    if (!a.quiet)
      std::cerr << "[vantage] experiment: " << name << " done in " << std::fixed
                << std::setprecision(1)
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                << " s\n";
  }
  if (finding) {
    writeFindSummary(a, ro, *store, find_md.str());
    return 0;
  }
  for (const std::string& dir : a.bundles) {
    const Bundle b = Bundle::load(dir);
    if (profile)
      if (const std::string w = otherRobotWarning(b, profile->name); !w.empty())
        std::cerr << "[vantage] warning: " << forCommandLine(Error(w, {"robot_profile"})) << "\n";
    if (!find_time_csv.is_open()) {
      find_time_csv.open(out / "find_time.csv");
      find_time_csv << kFindTimeCsvHeader;
      find_time_md << kFindTimeHeader;
    }
    findTimeWorld(fs::path(dir).filename().string(), b, sim::farApartStarts(b, true), robot, a,
                  find_time_md, find_time_csv);
  }
  if (!worlds.empty()) writeExploreSummary(a, profile, ro, md.str());
  if (find_time_csv.is_open()) {
    std::ofstream(out / "find_time.md")
        << "Expected time to find under the prior ("
        << (a.prior.object.empty() ? std::string("the bundle's: uniform over the container area")
                                   : "object " + a.prior.object)
        << "), exact: the ideal sensor, every container cell's first sight weighted by its prior "
           "mass (no placements drawn). Starts: the world's named ones (far-apart A, B, C for "
           "worlds and bundles without) and "
        << a.starts << " stratified ones (seed " << a.seed
        << "). E_oracle: the clairvoyant bound (each cell's earliest view from the start). "
           "Ratios are per start, paired, then averaged; the interval is a bootstrap over "
           "starts. Robot: "
        << (profile ? profile->name : std::string("defaults")) << ".\n\n"
        << find_time_md.str();
    std::cout << find_time_md.str() << "wrote " << (out / "find_time.csv").string()
              << ", find_time.md and plots/*_find_curve.png\n";
  }
  return 0;
}

struct SimArgs {
  std::string bundle, start, policy = "viewpoint_time", plot, sensor = "ideal", world,
                             noise = "auto", robot;
  std::vector<std::string> model_path;
  uint64_t seed = 1;
  FindArgs f;
  bool force = false, json = false;
  PriorArgs prior;
};

/// An episode as `vantage sim --json` prints it: its totals and every view, in order.
nlohmann::json episodeJson(const sim::Episode& e, const std::optional<RobotProfile>& profile) {
  nlohmann::json steps = nlohmann::json::array();
  for (const sim::Step& s : e.steps)
    steps.push_back({{"viewpoint", s.viewpoint},
                     {"x_m", static_cast<float>(s.x_m)},
                     {"y_m", static_cast<float>(s.y_m)},
                     {"yaw_rad", s.yaw_rad},
                     {"t_s", s.t_s},
                     {"coverage", s.coverage}});
  return {{"policy", e.policy},
          {"robot", profile ? config::toJson(*profile) : nlohmann::json(nullptr)},
          {"start", {e.start.x_m, e.start.y_m, e.start.yaw_rad}},
          {"views", e.steps.size()},
          {"time_s", e.time_s},
          {"path_m", e.path_m},
          {"coverage", e.coverage},
          {"given_up", e.given_up},
          {"end_reason", e.end_reason},
          {"steps", steps}};
}

/// The exact find-time statistics of an episode and the clairvoyant bound, as sim --json and the
/// experiment print them.
void addFindStats(nlohmann::json* j, const sim::FindStats& f, const sim::FindStats& bound) {
  (*j)["expected_time_to_find_s"] = f.expected_s;
  (*j)["median_time_to_find_s"] = f.median_s;
  (*j)["p90_time_to_find_s"] = f.p90_s;
  (*j)["found_within_600_s"] = f.found_within_horizon;
  (*j)["unseen_prior_mass"] = f.unseen_mass;
  (*j)["oracle_expected_time_to_find_s"] = bound.expected_s;
  (*j)["expected_over_oracle"] = bound.expected_s > 0 ? f.expected_s / bound.expected_s : 0.0;
}

/// sim --find: one search that ends when the target is recognised.
int runFindSim(const SimArgs& a, const Bundle& b, const World& w, const RenderOptions& ro,
               Policy policy, const Pose2& start, const RobotOptions& robot,
               const std::optional<RobotProfile>& profile) {
  const sim::FindOptions fo = findOptions(a.f.find, a.f.distractors, a.f.frames_per_view);
  const ModelStore store = ModelStore::load(a.f.models);
  store.classIndex(a.f.find);
  const ObjectCatalog catalog = config::loadCatalog(a.f.catalog, a.f.objects_dir);
  const Semantics sem =
      config::readSemantics((fs::path(VANTAGE_SOURCE_DIR) / "maps" / "semantics.yaml").string());
  const sim::FindScene scene = sim::placeFindScene(b, w, catalog, sem, fo, a.seed);
  const sim::Episode ideal = sim::runEpisode(b, start, policy, robot);
  const sim::FindTrial t = sim::runFindTrial(b, scene, store, start, policy, robot, ro, fo, ideal);
  const auto& tg = scene.objects.front();
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : scene.objects)
    objects.push_back({{"name", o.name},
                       {"class", o.cls},
                       {"on", o.support},
                       {"x_m", o.x_m},
                       {"y_m", o.y_m},
                       {"z_m", o.z_m}});
  const nlohmann::json j = {
      {"policy", t.episode.policy},
      {"robot", profile ? config::toJson(*profile) : nlohmann::json(nullptr)},
      {"find", a.f.find},
      {"objects", objects},
      {"outcome", t.result.stopped ? (t.result.correct ? "found" : "false_stop") : "not_found"},
      {"detected_on", t.result.detected_on},
      {"time_s", t.episode.time_s},
      {"ideal_find_s",
       std::isfinite(t.ideal_find_s) ? nlohmann::json(t.ideal_find_s) : nlohmann::json(nullptr)},
      {"views", t.result.views},
      {"views_target_visible", t.result.views_target_visible},
      {"misses", t.result.misses},
      {"missed_beyond_training_range", t.result.missed_beyond_range},
      {"missed_not_segmented", t.result.missed_unsegmented},
      {"missed_taken_for", t.result.missed_as},
      {"candidates", t.result.candidates},
      {"recognition_ms_per_view",
       t.result.views ? 1000 * t.result.recognition_s / t.result.views : 0.0},
      {"end_reason", t.episode.end_reason}};
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!a.plot.empty()) {
    writeAtomically(
        a.plot,
        [&](const std::filesystem::path& tmp) {
          sim::plotPaths(b, {&t.episode},
                         t.episode.policy + ": find the " + a.f.find + " (" + tg.name + ")",
                         tmp.string());
        },
        a.force, file_kind::kPng);
    std::cerr << "wrote " << a.plot << "\n";
  }
  return 0;
}

void writePathPlot(const Bundle& b, const sim::Episode& e, const SimArgs& a) {
  writeAtomically(
      a.plot,
      [&](const std::filesystem::path& tmp) { sim::plotPaths(b, {&e}, e.policy, tmp.string()); },
      a.force, file_kind::kPng);
}

int runSim(const SimArgs& a) {
  if (a.sensor != "ideal" && a.sensor != "rendered")
    throw Error("--sensor must be ideal (the bake's V) or rendered (depth frames + observe)");
  if (a.sensor == "rendered" && a.world.empty())
    throw Error("--sensor rendered needs --world WORLD (the world the bundle's map was made of)");
  if (!a.f.find.empty() && a.sensor != "rendered")
    throw Error("--find needs --sensor rendered --world WORLD (recognition sees rendered frames)");
  if (!a.f.find.empty() && a.f.models.empty())
    throw Error("--find " + a.f.find + " needs --models (a store from vantage train)");
  const RenderOptions ro = renderedSensorOptions(noiseFor(a.noise, !a.f.find.empty()), a.seed);
  const Policy policy = parsePolicy(a.policy);
  const Pose2 start = parsePoseArg(a.start, "--start", false);
  if (!a.plot.empty())
    checkFileOutput(a.plot, a.force, file_kind::kPng);  // before the search, not after
  const Bundle b = Bundle::load(a.bundle);
  std::optional<RobotProfile> profile;
  const RobotOptions robot = robotFor(a.robot, b, &profile);
  std::optional<World> world;
  std::unique_ptr<sim::RenderedSensor> rendered;
  if (a.sensor == "rendered") {
    SdfOptions sdf;
    for (const auto& p : a.model_path) sdf.model_path.emplace_back(p);
    world.emplace(loadWorld(a.world, sdf));
    warnIfOtherWorld(b, a.world);
    if (!a.f.find.empty()) return runFindSim(a, b, *world, ro, policy, start, robot, profile);
    rendered = std::make_unique<sim::RenderedSensor>(b, *world, ro);
  }
  SessionOptions so;
  so.policy = policy;
  so.robot = robot;
  so.prior = priorFor(b, a.prior);
  const Prior prior = so.prior.mass.empty() ? bundlePrior(b) : so.prior;
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Episode e =
      sim::runEpisode(b, start, so, 5000, rendered ? rendered->sensor() : sim::Sensor{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::FindStats found = sim::findStats(e.first_seen_s, prior.mass);
  const sim::FindStats bound = sim::findStats(sim::clairvoyantTimes(b, start, robot), prior.mass);
  if (a.json) {
    if (!a.plot.empty()) writePathPlot(b, e, a);
    nlohmann::json j = episodeJson(e, profile);
    j["prior"] = prior.source;
    addFindStats(&j, found, bound);
    std::cout << dumpJson(j) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(1) << e.policy << " (" << a.sensor << " sensor"
            << (profile ? ", robot " + profile->name : std::string())
            << (rendered ? std::string(", noise ") + noiseModelName(ro.noise.model) : "")
            << "): " << e.steps.size() << " views, " << e.time_s << " s, " << e.path_m
            << " m driven, " << 100 * e.coverage << "% of container area seen"
            << (std::isnan(b.coverageCeiling())
                    ? std::string()
                    : " (" +
                          std::to_string(static_cast<int>(std::lround(
                              100 * e.coverage / std::max(1e-9, b.coverageCeiling())))) +
                          "% of the " +
                          std::to_string(static_cast<int>(std::lround(100 * b.coverageCeiling()))) +
                          "% any reachable view sees)")
            << (e.given_up ? "; " + std::to_string(e.given_up) +
                                 " cells given up (V said seen, "
                                 "the sensor never saw them)"
                           : std::string())
            << "; ended: " << e.end_reason << "\n"
            << "expected time to find " << found.expected_s << " s (median " << found.median_s
            << ", p90 " << found.p90_s << "; clairvoyant bound " << bound.expected_s
            << " s), found within 600 s: " << std::setprecision(0)
            << 100 * found.found_within_horizon << "% of the prior"
            << (found.unseen_mass > 0
                    ? ", never seen: " +
                          std::to_string(static_cast<int>(std::lround(100 * found.unseen_mass))) +
                          "%"
                    : std::string())
            << "\n";
  if (rendered)
    std::cout << std::setprecision(1) << "rendered " << rendered->frames() << " frames: "
              << 1000 * rendered->renderSeconds() / std::max<int64_t>(1, rendered->frames())
              << " ms render + "
              << 1000 * rendered->observeSeconds() / std::max<int64_t>(1, rendered->frames())
              << " ms observe per frame; " << wall << " s in all\n";
  if (!a.plot.empty()) {
    writePathPlot(b, e, a);
    std::cout << "wrote " << a.plot << "\n";
  }
  return 0;
}

}  // namespace

Run addPlanCommand(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* c = app.add_subcommand("plan",
                                   "The next best viewpoint from a pose, as JSON (pose, score, "
                                   "NewA m², time s, path).");
  c->add_option("bundle", a->bundle, "bake bundle folder")->required();
  c->add_option("--pose", a->pose, "robot pose X,Y,YAW (m, m, rad)")->required();
  c->add_option("--policy", a->policy,
                "viewpoint_time (default), viewpoint_only, frontier, frontier_clusters or "
                "expected_time");
  addPriorOptions(c, &a->prior);
  c->add_option("--explored", a->explored, "explored mask (.npy uint8, one per container cell)");
  c->add_option("--write-explored", a->write_explored,
                "write the mask after taking the chosen view (replaces a mask of this bundle)");
  c->add_flag("--force", a->force, "replace a --write-explored file that is not a mask");
  c->add_option("--map", a->map, "refuse the bundle unless it was baked from this map");
  c->add_option("--blacklist", a->blacklist, "viewpoint indices never to choose")->delimiter(',');
  c->add_option("--region", a->region, "only viewpoints inside this polygon: X,Y;X,Y;X,Y");
  c->add_option("--robot", a->robot,
                "robot profile (maps/robots NAME or a file): its speeds, tilt speed and dwell "
                "time the views (default 0.3 m/s, 0.6 rad/s, 1 s)");
  c->add_option("--camera-tilt", a->camera_tilt_deg,
                "the camera's tilt now, degrees beyond the mount's pitch (bundles baked with "
                "tilts; default 0)");
  return [a]() { return runPlan(*a); };
}

Run addSimCommand(CLI::App& app) {
  auto a = std::make_shared<SimArgs>();
  CLI::App* c = app.add_subcommand(
      "sim", "Simulate one search (ideal or rendered sensor) and plot its path.");
  c->add_option("bundle", a->bundle, "bake bundle folder")->required();
  c->add_option("--start", a->start, "start pose X,Y,YAW")->required();
  c->add_option("--policy", a->policy,
                "viewpoint_time (default), viewpoint_only, frontier, frontier_clusters or "
                "expected_time");
  addPriorOptions(c, &a->prior);
  c->add_option("--plot", a->plot, "write the path over the potential location map (PNG)");
  c->add_flag("--force", a->force, "replace an existing --plot file");
  c->add_flag("--json", a->json,
              "print the episode as JSON: totals and each view (viewpoint index, pose, time, "
              "coverage); the ideal or rendered sensor, not --find");
  c->add_option("--robot", a->robot,
                "robot profile (maps/robots NAME or a file): its speeds, tilt speed and dwell");
  c->add_option("--sensor", a->sensor,
                "ideal (each view explores its row of V; default) or rendered (each view renders "
                "a depth frame of --world and explores what observe finds in it)");
  c->add_option("--world", a->world, "the world, for --sensor rendered");
  c->add_option("--noise", a->noise,
                "noise model of the rendered sensor (default none; nguyen2012 with --find)");
  c->add_option(
       "--seed", a->seed,
       "noise seed; each viewpoint's frame is seeded from it and the viewpoint (default 1)")
      ->check(seedValidator());
  c->add_option("--model-path", a->model_path, "folders with Gazebo models (model://NAME)")
      ->delimiter(',')
      ->check(folderValidator());
  addFindOptions(c, &a->f,
                 "place an object of this class (and distractors) on random container cells and "
                 "search until recognition finds it (needs --models, --sensor rendered)");
  return [a]() { return runSim(*a); };
}

Run addExperimentCommand(CLI::App& app) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* c =
      app.add_subcommand("experiment",
                         "The paper's experiment: every built-in world and the "
                         "shared small house and cafe, starts A/B/C, five policies: time to "
                         "explore, time to find random objects; CSV, Markdown, bar charts, paths.");
  c->add_option("-o,--output", a->out, "output folder (default out/experiment)");
  c->add_option("--shared-data", a->shared, "folder of the shared data (default ../shared/data)");
  c->add_option("--worlds", a->worlds, "only these worlds (office, lab, ..., small_house, cafe)")
      ->delimiter(',');
  c->add_option("--placements", a->placements, "random object placements per world (default 500)");
  c->add_option("--seed", a->seed, "random seed (default 1)")->check(seedValidator());
  c->add_flag("-q,--quiet", a->quiet, "no progress");
  c->add_option("--robot", a->robot,
                "robot profile (maps/robots NAME or a file) for the maps, bakes and searches");
  c->add_option("--sensor", a->sensor, "ideal (default) or rendered (depth frames + observe)");
  c->add_option("--noise", a->noise,
                "noise model of the rendered sensor (default none; nguyen2012 with --find)");
  addFindOptions(c, &a->f,
                 "searches with recognition in the loop for this class instead (needs --models)");
  c->add_option("--starts", a->starts,
                "stratified starts per world (seeded) besides the named ones, for the expected "
                "time to find (default 20; 0: none)")
      ->check(CLI::Range(0, 1000));
  addPriorOptions(c, &a->prior);
  c->add_option("--policies", a->policies,
                "policies of the explore and --find tables (default all five)")
      ->delimiter(',');
  c->add_option("--bundles", a->bundles,
                "bundles baked already (e.g. of real OctoMaps): the expected-time comparison on "
                "each, from far-apart and stratified starts (only these unless --worlds)")
      ->delimiter(',');
  c->add_option("--find-placements", a->find_placements,
                "placements of target and distractors per world for --find (default 12)");
  return [a]() { return runExperiment(*a); };
}

}  // namespace vantage::cli
