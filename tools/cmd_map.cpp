// vantage map WORLD -o MAP.bt: a world (scene YAML or Gazebo SDF) to an OctoMap, plus
// MAP.bt.json recording the options, input hashes and statistics that made it.
#include <octomap/OcTree.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.h"
#include "vantage/config/config.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"
#include "vantage/precompute/octomap_io.h"

namespace vantage::cli {

namespace fs = std::filesystem;

namespace {

struct MapArgs {
  std::string world, output, config;
  std::vector<std::string> model_path, seed_poses;
  std::string geometry = "visual", bounds, robot;
  std::optional<RobotProfile> profile;
  bool force = false, quiet = false, strict = false;
  MapOptions options;
  // Command-line values override the config file only when given.
  std::optional<double> resolution, stride, angular, range, radius;
  std::optional<std::string> insertion;
  std::vector<double> heights;
};

/// MAP.bt.json: the command, the options, every input file's hash, what the build did.
nlohmann::json provenanceRecord(const MapArgs& a, const World& world, const MapBuildStats& s,
                                const MapStats& ms, double seconds_load) {
  std::error_code ec;
  nlohmann::json inputs = nlohmann::json::array();
  std::set<fs::path> seen;
  std::string all_hashes;
  for (const auto& f : world.input_files) {
    const fs::path c = fs::weakly_canonical(f, ec);
    if (!seen.insert(c).second) continue;
    const std::string h = sha256File(f);
    all_hashes += h;
    inputs.push_back({{"path", f.string()}, {"sha256", h}});
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& p : world.skipped)
    skipped.push_back({{"name", p.name}, {"where", p.where}, {"reason", p.reason}});
  nlohmann::json starts = nlohmann::json::object();
  for (const auto& [name, p] : world.start_poses) starts[name] = {p.x_m, p.y_m, p.yaw_rad};
  // --seed-pose: where this robot starts too (the bake's coverage ceiling starts there).
  for (size_t i = 0; i < a.options.extra_seeds.size(); ++i) {
    const Pose2& p = a.options.extra_seeds[i];
    starts["seed_pose_" + std::to_string(i + 1)] = {p.x_m, p.y_m, p.yaw_rad};
  }
  return nlohmann::json{{"format", "vantage-map-provenance/1"},
                        {"vantage_version", VANTAGE_VERSION},
                        {"created_utc", utcNow()},
                        {"command", commandLine()},
                        {"world",
                         {{"path", a.world},
                          {"name", world.name},
                          {"objects", world.objects.size()},
                          {"triangles", world.mesh.triangles.size()},
                          {"geometry", a.geometry},
                          {"start_poses", starts},
                          {"skipped", skipped},
                          {"warnings", world.warnings}}},
                        {"inputs_sha256", sha256Hex(all_hashes)},
                        {"inputs", inputs},
                        {"options", config::toJson(a.options)},
                        {"robot", a.profile ? config::toJson(*a.profile) : nlohmann::json(nullptr)},
                        {"build",
                         {{"navigable_cells", s.navigable_cells},
                          {"scan_positions", s.scan_positions},
                          {"scans", s.scans},
                          {"rays", s.rays},
                          {"ray_hits", s.ray_hits},
                          {"surface_voxels", s.surface_voxels},
                          {"observed_surface_voxels", s.observed_surface_voxels},
                          {"grid_size", {s.grid.size[0], s.grid.size[1], s.grid.size[2]}},
                          {"seconds",
                           {{"load", seconds_load},
                            {"voxelize", s.seconds_voxelize},
                            {"navigable", s.seconds_navigable},
                            {"scan", s.seconds_scan},
                            {"octree", s.seconds_octree}}}}},
                        {"map", config::toJson(ms)}};
}

int runMap(MapArgs& a) {
  MapOptions& o = a.options;
  if (!a.robot.empty()) {
    a.profile = loadRobotProfile(a.robot);
    config::applyRobotProfile(*a.profile, &o);
  }
  if (!a.config.empty()) config::applyMapConfig(a.config, &o);
  if (a.resolution) o.resolution_m = *a.resolution;
  if (a.stride) o.scan_stride_m = *a.stride;
  if (a.angular) o.angular_step_deg = *a.angular;
  if (a.range) o.max_range_m = *a.range;
  if (a.radius) o.robot_radius_m = *a.radius;
  if (a.insertion) o.insertion = *a.insertion;
  if (!a.heights.empty()) o.sensor_heights_m = a.heights;
  for (const auto& s : a.seed_poses) o.extra_seeds.push_back(parsePoseArg(s, "--seed-pose", true));
  std::string why;
  if (!o.isValid(&why)) throw Error("invalid map option: " + why);
  const fs::path out(a.output);
  if (out.extension() != ".bt" && out.extension() != ".ot")
    throw Error(a.output + ": the map output must end in .bt (binary OctoMap) or .ot");
  const fs::path meta = fs::path(a.output + ".json");
  checkFileOutput(out, a.force, file_kind::kOctoMap);
  checkFileOutput(meta, a.force, file_kind::kRecord);
  std::error_code ec;

  const auto t0 = std::chrono::steady_clock::now();
  SdfOptions sdf;
  sdf.geometry = a.geometry;
  sdf.strict = a.strict;
  sdf.progress = progressPrinter(a.quiet);
  if (!a.bounds.empty()) sdf.bounds = parseBounds(a.bounds);
  for (const auto& p : a.model_path) sdf.model_path.emplace_back(p);
  const World world = loadWorld(a.world, sdf);
  const double seconds_load =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) {
    for (const auto& w : world.warnings) std::cerr << "[vantage] warning: " << w << "\n";
    std::cerr << "[vantage] world '" << world.name << "': " << world.objects.size() << " objects, "
              << world.mesh.triangles.size() << " triangles (" << std::fixed << std::setprecision(2)
              << seconds_load << " s)\n";
  }
  MapResult r = buildMap(world, o, progressPrinter(a.quiet));
  const MapStats ms = computeMapStats(*r.tree);

  const MapBuildStats& s = r.stats;
  nlohmann::json j = provenanceRecord(a, world, s, ms, seconds_load);

  // The map and its record appear together: both written to temporaries first, then renamed.
  // The record holds the map's hash, so one left from another map is never read for this one
  // (readMapRecord), should a run be killed between the two renames.
  AtomicOutputs outputs(a.force);
  outputs.file(
      out,
      [&](const fs::path& tmp) {
        writeOctoMapFile(*r.tree, tmp, out);
        j["map_sha256"] = sha256File(tmp);
      },
      file_kind::kOctoMap);
  outputs.file(
      meta,
      [&](const fs::path& tmp) {
        std::ofstream m(tmp);
        m << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        finishWrite(m, meta);
      },
      file_kind::kRecord);
  outputs.commit();

  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << std::fixed << std::setprecision(2) << "wrote " << out.string() << " ("
            << fs::file_size(out) / 1024.0 << " KiB) and " << meta.string() << " in " << total
            << " s: " << s.scans << " scans, " << s.rays / 1e6 << " M rays, " << ms.occupied_voxels
            << " occupied / " << ms.free_voxels << " free voxels, " << std::setprecision(1)
            << (s.surface_voxels ? 100.0 * s.observed_surface_voxels / s.surface_voxels : 0.0)
            << "% of surface voxels observed\n";
  return 0;
}

}  // namespace

Run addMapCommand(CLI::App& app) {
  auto a = std::make_shared<MapArgs>();
  CLI::App* c = app.add_subcommand(
      "map",
      "Turn a world (scene .yaml or Gazebo .world/.sdf) into an OctoMap the way a robot would map "
      "it: simulated 3D scans from the navigable floor (Embree ray casting); seen surfaces "
      "occupied, space the rays crossed free, the rest unknown. Writes MAP.bt and MAP.bt.json "
      "(options, input hashes, statistics).");
  c->add_option("world", a->world, "world file (.yaml scene, .world/.sdf Gazebo)")->required();
  c->add_option("-o,--output", a->output, "output map (.bt or .ot)")->required();
  c->add_option("--config", a->config, "YAML config; its 'map:' section sets options")
      ->check(CLI::ExistingFile);
  c->add_option("--resolution", a->resolution, "voxel size in m (default 0.05)");
  c->add_option("--scan-stride", a->stride, "spacing of scan positions in m (default 1.0)");
  c->add_option("--sensor-heights", a->heights,
                "sensor heights above the floor in m "
                "(default 0.4 1.0 1.6)")
      ->delimiter(',');
  c->add_option("--angular-step", a->angular, "scan angular step in degrees (default 1.0)");
  c->add_option("--max-range", a->range, "sensor max range in m (default 10)");
  c->add_option("--robot-radius", a->radius, "mapping robot radius in m (default 0.20)");
  c->add_option("--insertion", a->insertion,
                "dense (default) or octomap (insertPointCloud; "
                "slow baseline)")
      ->check(CLI::IsMember({"dense", "octomap"}));
  c->add_option("--seed-pose", a->seed_poses,
                "X,Y[,YAW]: also map the floor region around "
                "this pose, and start searches there (recorded as a start pose; repeatable)");
  c->add_option(
       "--model-path", a->model_path,
       "folder holding Gazebo models for model:// "
       "(repeatable; then GAZEBO_MODEL_PATH, GZ_SIM_RESOURCE_PATH, the world's ../models and "
       "models/; relative URIs also GAZEBO_RESOURCE_PATH, the world's folder and its "
       "parent)")
      ->check(folderValidator());
  c->add_option("--geometry", a->geometry, "Gazebo geometry to map: visual or collision")
      ->check(CLI::IsMember({"visual", "collision"}));
  c->add_option("--robot", a->robot,
                "robot profile (maps/robots NAME or a file): the mapping robot's radius; recorded "
                "in MAP.bt.json");
  c->add_flag("--strict", a->strict,
              "a model or mesh that cannot be loaded is an error (default: a warning, the piece "
              "skipped and listed in MAP.bt.json, as Gazebo loads such a world)");
  c->add_option("--bounds", a->bounds,
                "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (m): map only objects inside this box (default: "
                "the world's main region; objects more than 100 m from the rest are skipped)");
  c->add_flag("--force", a->force, "overwrite an existing output");
  c->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  return [a]() { return runMap(*a); };
}

}  // namespace vantage::cli
