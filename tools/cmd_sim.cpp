// vantage plan (one next-best-view decision), vantage sim (one search episode) and
// vantage experiment (the paper's §6.1 comparison over every world, start and policy).
#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "commands.h"
#include "rendered_sensor.h"
#include "sim.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/search.h"

namespace vantage::cli {

namespace fs = std::filesystem;

namespace {

/// "x,y;x,y;x,y" → polygon.
std::vector<std::array<double, 2>> parseRegion(const std::string& text) {
  std::vector<std::array<double, 2>> poly;
  std::stringstream ss(text);
  std::string point;
  while (std::getline(ss, point, ';')) {
    double x = 0, y = 0;
    char comma = 0;
    std::stringstream ps(point);
    if (!(ps >> x >> comma >> y) || comma != ',')
      throw Error("--region '" + text + "': expected X,Y;X,Y;X,Y (at least 3 corners, metres)");
    poly.push_back({x, y});
  }
  if (poly.size() < 3) throw Error("--region '" + text + "': a region needs at least 3 corners");
  return poly;
}

struct PlanArgs {
  std::string bundle, pose, explored, write_explored, policy = "viewpoint_time", map, region;
  std::vector<int64_t> blacklist;
};

int runPlan(const PlanArgs& a) {
  const Policy policy = parsePolicy(a.policy);
  const Pose2 pose = parsePoseArg(a.pose, "--pose", false);
  BundleLoadOptions lo;
  lo.expected_map = a.map;
  const Bundle b = Bundle::load(a.bundle, lo);
  SearchState s(b);
  if (!a.explored.empty()) s.setExploredMask(readExploredMask(a.explored, b.cells()));
  const RobotOptions r;
  const TravelTimes tt = travelTimes(b, pose);
  DecideOptions d;
  d.blacklist = a.blacklist;
  if (!a.region.empty()) d.region = parseRegion(a.region);
  const Decision dec = decide(b, s, tt, pose, policy, r, d);
  nlohmann::json j = {{"policy", policyName(policy)},
                      {"explored_m2", s.prevAreaM2()},
                      {"total_m2", s.totalAreaM2()}};
  if (dec.viewpoint < 0 && s.exploredCount() < b.cells() &&
      dec.why_none.find("no viewpoint is reachable") != std::string::npos)
    throw Error(a.bundle + ": " + dec.why_none + " at pose " + a.pose);
  if (dec.viewpoint < 0) {
    j["viewpoint"] = nullptr;  // the search is over: nothing reachable adds area
    j["reason"] = dec.why_none;
  } else {
    const int64_t p = dec.viewpoint / b.orientations;
    j["viewpoint"] = {{"index", dec.viewpoint},
                      {"x_m", b.positions[p][0]},
                      {"y_m", b.positions[p][1]},
                      {"yaw_rad", b.yaw_rad[dec.viewpoint % b.orientations]}};
    j["score"] = dec.score;
    j["new_area_m2"] = dec.new_area_m2;
    j["time_s"] = dec.time_s;
    j["path_length_m"] = dec.path_m;
    nlohmann::json path = nlohmann::json::array();
    for (int32_t c : tt.path(b.cell_of_position[p]))
      path.push_back({b.origin_x_m + (c % b.grid_width + 0.5) * b.stride_m,
                      b.origin_y_m + (c / b.grid_width + 0.5) * b.stride_m});
    j["path_m"] = path;
    if (!a.write_explored.empty()) {
      s.observe(dec.viewpoint);  // the ideal sensor: the view's cells become explored
      writeNpy(a.write_explored, {b.cells()}, s.exploredMask());
      j["wrote_explored"] = a.write_explored;
    }
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

struct ExperimentArgs {
  std::string out = "out/experiment", shared = "../shared/data";
  std::vector<std::string> worlds;
  int placements = 500;
  uint64_t seed = 1;
  bool quiet = false;
  std::string sensor = "ideal", noise = "none";
};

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

int runExperiment(const ExperimentArgs& a) {
  if (a.sensor != "ideal" && a.sensor != "rendered")
    throw Error("--sensor must be ideal (the bake's V) or rendered (depth frames + observe)");
  const RenderOptions ro = renderedSensorOptions(a.noise, a.seed);
  const fs::path out(a.out);
  fs::create_directories(out / "maps");
  fs::create_directories(out / "bundles");
  fs::create_directories(out / "plots");
  const fs::path maps_dir = fs::path(VANTAGE_SOURCE_DIR) / "maps";
  const auto worlds = experimentWorlds(a, maps_dir);
  const Semantics sem = readSemantics((maps_dir / "semantics.yaml").string());
  const RobotOptions robot;
  std::ofstream csv(out / "results.csv");
  csv << "world,start,start_x_m,start_y_m,policy,views,explore_time_s,path_m,coverage,"
         "mean_find_s,median_find_s,found_fraction,given_up_cells,end_reason\n";
  std::ostringstream md;
  md << "| world | start | viewpoint_time explore s | viewpoint_only explore s | frontier explore "
        "s | "
        "viewpoint_time find s | viewpoint_only find s | frontier find s "
        "|\n|---|---|---|---|---|---|---|---|\n";
  const Policy policies[3] = {Policy::kViewpointTime, Policy::kViewpointOnly, Policy::kFrontier};
  for (const auto& [name, path] : worlds) {
    const auto t0 = std::chrono::steady_clock::now();
    // Map and bake as the user would (the same library calls as vantage map / bake).
    const World w = loadWorld(path);
    const MapResult m = buildMap(w, MapOptions{});
    const fs::path bt = out / "maps" / (name + ".bt");
    writeOctoMap(*m.tree, bt, true);
    const VoxelMap vm = VoxelMap::fromOcTree(*m.tree);
    BakeOptions bo;
    const BakeResult br = bake(vm, sem, bo);
    const fs::path bdir = out / "bundles" / name;
    const std::string sem_path = (maps_dir / "semantics.yaml").string();
    writeBundle(bdir, br, bo, bundle::provenanceFor(bt, sem_path, commandLine(), VANTAGE_VERSION),
                true);
    BundleLoadOptions lo;
    lo.verify_hashes = false;
    const Bundle b = Bundle::load(bdir, lo);
    std::vector<std::pair<std::string, Pose2>> starts;
    for (const auto& [sn, p] : w.start_poses) starts.emplace_back(sn, p);
    if (starts.empty()) starts = sim::farApartStarts(b);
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
      md << "| " << name << " | " << sn << " |";
      for (const auto& e : eps)
        md << " " << std::fixed << std::setprecision(0) << e.time_s << " (" << std::setprecision(0)
           << 100 * e.coverage << "%) |";
      for (const auto& e : eps) {
        const auto f = findTimes(e, placements);
        md << " " << std::setprecision(0) << f[0] << " |";
        csv << name << "," << sn << "," << sp.x_m << "," << sp.y_m << "," << e.policy << ","
            << e.steps.size() << "," << e.time_s << "," << e.path_m << "," << e.coverage << ","
            << f[0] << "," << f[1] << "," << f[2] << "," << e.given_up << ",\"" << e.end_reason
            << "\"\n";
        ex.push_back(e.time_s);
        fi.push_back(f[0]);
      }
      md << "\n";
      explore_bars.push_back(ex);
      find_bars.push_back(fi);
      start_names.push_back(sn);
      sim::plotPaths(b, {&eps[0], &eps[1], &eps[2]}, name + " from " + sn,
                     (out / "plots" / (name + "_paths_" + sn + ".png")).string());
    }
    const std::vector<std::string> series = {"viewpoint_time", "viewpoint_only", "frontier"};
    sim::plotBars(name + ": time to explore all container area", start_names, series, explore_bars,
                  "seconds", (out / "plots" / (name + "_explore.png")).string());
    sim::plotBars(name + ": mean time to find an object", start_names, series, find_bars, "seconds",
                  (out / "plots" / (name + "_find.png")).string());
    if (!a.quiet)
      std::cerr << "[vantage] experiment: " << name << " done in " << std::fixed
                << std::setprecision(1)
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                << " s\n";
  }
  std::ofstream(out / "results.md")
      << "Sensor: " << a.sensor
      << (a.sensor == "rendered" ? std::string(" (noise ") + noiseModelName(ro.noise.model) + ")"
                                 : std::string(" (each view explores its row of V)"))
      << ". Explore: time until nothing reachable adds area (final coverage); "
         "find: mean over "
      << a.placements << " random object cells (seed " << a.seed << ").\n\n"
      << md.str();
  std::cout << md.str() << "wrote " << (out / "results.csv").string()
            << ", results.md and plots/\n";
  return 0;
}

struct SimArgs {
  std::string bundle, start, policy = "viewpoint_time", plot, sensor = "ideal", world,
                             noise = "none";
  std::vector<std::string> model_path;
  uint64_t seed = 1;
};

int runSim(const SimArgs& a) {
  if (a.sensor != "ideal" && a.sensor != "rendered")
    throw Error("--sensor must be ideal (the bake's V) or rendered (depth frames + observe)");
  if (a.sensor == "rendered" && a.world.empty())
    throw Error("--sensor rendered needs --world WORLD (the world the bundle's map was made of)");
  const RenderOptions ro = renderedSensorOptions(a.noise, a.seed);
  const Policy policy = parsePolicy(a.policy);
  const Pose2 start = parsePoseArg(a.start, "--start", false);
  const Bundle b = Bundle::load(a.bundle);
  std::optional<World> world;
  std::unique_ptr<sim::RenderedSensor> rendered;
  if (a.sensor == "rendered") {
    SdfOptions sdf;
    for (const auto& p : a.model_path) sdf.model_path.emplace_back(p);
    world.emplace(loadWorld(a.world, sdf));
    warnIfOtherWorld(b, a.world);
    rendered = std::make_unique<sim::RenderedSensor>(b, *world, ro);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Episode e = sim::runEpisode(b, start, policy, RobotOptions{}, 5000,
                                         rendered ? rendered->sensor() : sim::Sensor{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << std::fixed << std::setprecision(1) << e.policy << " (" << a.sensor << " sensor"
            << (rendered ? std::string(", noise ") + noiseModelName(ro.noise.model) : "")
            << "): " << e.steps.size() << " views, " << e.time_s << " s, " << e.path_m
            << " m driven, " << 100 * e.coverage << "% of container area seen"
            << (e.given_up ? "; " + std::to_string(e.given_up) +
                                 " cells given up (V said seen, "
                                 "the sensor never saw them)"
                           : std::string())
            << "; ended: " << e.end_reason << "\n";
  if (rendered)
    std::cout << std::setprecision(1) << "rendered " << rendered->frames() << " frames: "
              << 1000 * rendered->renderSeconds() / std::max<int64_t>(1, rendered->frames())
              << " ms render + "
              << 1000 * rendered->observeSeconds() / std::max<int64_t>(1, rendered->frames())
              << " ms observe per frame; " << wall << " s in all\n";
  if (!a.plot.empty()) {
    sim::plotPaths(b, {&e}, e.policy, a.plot);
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
  c->add_option("--policy", a->policy, "viewpoint_time (default), viewpoint_only or frontier");
  c->add_option("--explored", a->explored, "explored mask (.npy uint8, one per container cell)");
  c->add_option("--write-explored", a->write_explored,
                "write the mask after taking the chosen view");
  c->add_option("--map", a->map, "refuse the bundle unless it was baked from this map");
  c->add_option("--blacklist", a->blacklist, "viewpoint indices never to choose")->delimiter(',');
  c->add_option("--region", a->region, "only viewpoints inside this polygon: X,Y;X,Y;X,Y");
  return [a]() { return runPlan(*a); };
}

Run addSimCommand(CLI::App& app) {
  auto a = std::make_shared<SimArgs>();
  CLI::App* c = app.add_subcommand(
      "sim", "Simulate one search (ideal or rendered sensor) and plot its path.");
  c->add_option("bundle", a->bundle, "bake bundle folder")->required();
  c->add_option("--start", a->start, "start pose X,Y,YAW")->required();
  c->add_option("--policy", a->policy, "viewpoint_time (default), viewpoint_only or frontier");
  c->add_option("--plot", a->plot, "write the path over the potential location map (PNG)");
  c->add_option("--sensor", a->sensor,
                "ideal (each view explores its row of V; default) or rendered (each view renders "
                "a depth frame of --world and explores what observe finds in it)");
  c->add_option("--world", a->world, "the world, for --sensor rendered");
  c->add_option("--noise", a->noise, "noise model of the rendered sensor (default none)");
  c->add_option(
      "--seed", a->seed,
      "noise seed; each viewpoint's frame is seeded from it and the viewpoint (default 1)");
  c->add_option("--model-path", a->model_path, "folders with Gazebo models (model://NAME)")
      ->delimiter(',');
  return [a]() { return runSim(*a); };
}

Run addExperimentCommand(CLI::App& app) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* c =
      app.add_subcommand("experiment",
                         "The paper's experiment: every built-in world and the "
                         "shared small house and cafe, starts A/B/C, three policies: time to "
                         "explore, time to find random objects; CSV, Markdown, bar charts, paths.");
  c->add_option("-o,--output", a->out, "output folder (default out/experiment)");
  c->add_option("--shared-data", a->shared, "folder of the shared data (default ../shared/data)");
  c->add_option("--worlds", a->worlds, "only these worlds (office, lab, ..., small_house, cafe)")
      ->delimiter(',');
  c->add_option("--placements", a->placements, "random object placements per world (default 500)");
  c->add_option("--seed", a->seed, "random seed (default 1)");
  c->add_flag("-q,--quiet", a->quiet, "no progress");
  c->add_option("--sensor", a->sensor, "ideal (default) or rendered (depth frames + observe)");
  c->add_option("--noise", a->noise, "noise model of the rendered sensor (default none)");
  return [a]() { return runExperiment(*a); };
}

}  // namespace vantage::cli
