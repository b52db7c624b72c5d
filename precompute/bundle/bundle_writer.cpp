// The bundle writer: a bake's result as one folder, in the format vantage/core/bundle_format.h
// owns, written atomically.
#include "vantage/precompute/bundle_writer.h"

#include <octomap/OcTree.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatmaps.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"
#include "vantage/core/image.h"
#include "vantage/core/map_server.h"
#include "vantage/core/npy.h"
#include "vantage/core/sparse.h"
#include "vantage/densebake/problem.h"
#include "vantage/precompute/octomap_io.h"

namespace vantage {

namespace fs = std::filesystem;
namespace files = bundle::files;

namespace {

/// The potential location map as a map_server pair (free 254, occupied 0, unknown 205,
/// container 50: map_server reads containers as occupied, the robot cannot drive through a
/// table) and the container labels as a 16-bit PNG (rows top down, like the PGM).
void writePotentialMap(const fs::path& dir, const PotentialMap& p) {
  std::vector<uint8_t> px(p.cells.size());
  for (size_t c = 0; c < px.size(); ++c) {
    static const uint8_t value[4] = {205, 254, 0, 50};
    px[c] = value[static_cast<int>(p.cells[c])];
  }
  writeMapServerPair(dir / files::kPotentialYaml, files::kPotentialPgm, p.width, p.height, px,
                     p.resolution_m, p.origin_x_m, p.origin_y_m);
  std::vector<uint16_t> labels(p.labels.size());
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i)
      labels[static_cast<size_t>(p.height - 1 - j) * p.width + i] =
          static_cast<uint16_t>(p.labels[p.at(i, j)]);
  writeGrayPng(dir / files::kLabels, p.width, p.height, labels, true);
}

void writeContainers(const fs::path& dir, const ContainerResult& r) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : r.containers)
    list.push_back({{"id", c.id},
                    {"name", c.name},
                    {"class", c.cls},
                    {"hand_given", c.hand_given},
                    {"area_m2", c.area_m2},
                    {"height_m", c.height_m},
                    {"cells", c.target_count},
                    {"first_target", c.first_target},
                    {"outline_m", c.outline}});
  std::ofstream f(dir / files::kContainers);
  f << nlohmann::json{{"total_area_m2", r.total_area_m2}, {"containers", list}}.dump(
           2, ' ', false, nlohmann::json::error_handler_t::replace)
    << "\n";
  finishWrite(f, dir / files::kContainers);
}

/// Viewpoints (x, y, yaw, + tilt when tilts are used; position-major, orientation-minor), targets
/// (x, y, z, container id), strengths, V and Vᵀ.
void writeArrays(const fs::path& dir, const BakeResult& r, bool tilted) {
  const auto& vps = r.viewpoints;
  const int cols = tilted ? 4 : 3;
  std::vector<float> vp;
  vp.reserve(static_cast<size_t>(vps.count()) * cols);
  for (const auto& pos : vps.positions)
    for (int o = 0; o < vps.orientations(); ++o) {
      vp.insert(vp.end(), {pos[0], pos[1], static_cast<float>(vps.yaw_rad[o])});
      if (tilted) vp.push_back(static_cast<float>(vps.tilt_rad[o]));
    }
  writeNpy(dir / files::kViewpoints, {vps.count(), cols}, vp);
  const auto& t = r.containers.targets;
  std::vector<float> tg;
  tg.reserve(t.points.size() * 4);
  for (size_t n = 0; n < t.points.size(); ++n) {
    tg.insert(tg.end(), t.points[n].begin(), t.points[n].end());
    tg.push_back(static_cast<float>(t.container[n]));
  }
  writeNpy(dir / files::kTargets, {static_cast<int64_t>(t.points.size()), 4}, tg);
  const auto& s = r.strengths;
  writeNpy(dir / files::kStrength, {s.orientations, s.height, s.width}, s.s);
  writeNpy(dir / files::kStrengthFused, {s.height, s.width}, s.fused);
  const auto size = [](const auto& v) {
    return std::vector<int64_t>{static_cast<int64_t>(v.size())};
  };
  // V packed (a quarter of its plain CSR bytes) and written while Vᵀ, packed by the bake, is.
  const auto write = [&](const PackedPattern& p, const char* offsets_file, const char* rows_file) {
    writeNpy(dir / offsets_file, size(p.offsets), p.offsets);
    writeNpy(dir / rows_file, size(p.bytes), p.bytes);
  };
  tbb::parallel_invoke([&] { write(packPattern(r.visibility), files::kVOffsets, files::kVRows); },
                       [&] { write(r.visibility_t, files::kVtOffsets, files::kVtRows); });
}

bundle::Manifest manifestOf(const BakeResult& r, const BakeOptions& opt,
                            const bundle::Provenance& provenance) {
  bundle::Manifest m;
  m.provenance = provenance;
  const auto& g = r.map_grid;
  m.map_resolution_m = g.resolution_m;
  for (int a = 0; a < 3; ++a) {
    m.map_grid_origin_m[a] = g.origin_m[a];
    m.map_grid_size[a] = g.size[a];
  }
  m.options_json = optionsRecord(opt);
  m.coverage_json = r.coverage.json();
  const auto& vps = r.viewpoints;
  const auto& p = r.potential;
  auto& s = m.sizes;
  s.positions = static_cast<int64_t>(vps.positions.size());
  s.orientations = vps.orientations();
  s.viewpoints = vps.count();
  s.targets = static_cast<int64_t>(r.containers.targets.points.size());
  s.containers = static_cast<int64_t>(r.containers.containers.size());
  s.visibility_nnz = r.visibility.nnz();
  s.total_area_m2 = r.containers.total_area_m2;
  s.viewpoint_grid = {vps.grid_width, vps.grid_height, vps.stride_m, vps.origin_x_m,
                      vps.origin_y_m};
  s.potential_map = {p.width, p.height, p.resolution_m, p.origin_x_m, p.origin_y_m};
  m.timings_s = r.seconds;
  m.floor_height_m = r.floor_height_m;
  const auto& vs = r.visibility_stats;
  m.visibility = {backendName(opt.backend), vs.device, vs.tiles, vs.rays,
                  vs.pairs_tested,          vs.seconds};
  return m;
}

}  // namespace

std::vector<std::array<double, 2>> mapStartPositions(const fs::path& map) {
  std::vector<std::array<double, 2>> starts;
  const MapRecord record = readMapRecord(map);  // only a record of this very map
  const nlohmann::json j = nlohmann::json::parse(record.json, nullptr, false);
  if (!j.is_object() || !j.contains("world") || !j["world"].is_object()) return starts;
  const auto& w = j["world"];
  if (!w.contains("start_poses") || !w["start_poses"].is_object()) return starts;
  for (const auto& [name, p] : w["start_poses"].items())
    if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number()) {
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (std::isfinite(x) && std::isfinite(y)) starts.push_back({x, y});
    }
  return starts;
}

namespace {
/// The staged bundle `tmp` read as its readers read it; any refusal keeps it from landing.
void readBack(const fs::path& dir, const fs::path& tmp, const StagedCheck& read_back) {
  try {
    if (read_back) {
      read_back(tmp);  // the whole reader: these checks and every other
    } else {
      const bundle::Manifest back = bundle::readManifest(tmp);
      if (const auto damaged = bundle::damagedFiles(tmp, back); !damaged.empty())
        throw Error(damaged.front());
      bundle::checkDerived(tmp, back);
    }
  } catch (const Error& e) {
    throw Error(dir.string() + ": the bundle written does not read back, so it is not kept (" +
                e.what() + "); this is a bug in vantage bake: please report it");
  }
}
}  // namespace

void writeBundle(const fs::path& dir, const BakeResult& r, const BakeOptions& opt,
                 const bundle::Provenance& provenance, bool overwrite,
                 const StagedCheck& read_back) {
  if (provenance.map.sha256.empty())
    throw Error(dir.string() +
                ": the bundle's provenance must name the baked map and its SHA-256 (a bundle "
                "without them is refused by its readers); fill it with bundle::provenanceFor");
  bundle::Manifest m = manifestOf(r, opt, provenance);
  AtomicOutputs out(overwrite);
  out.folder(
      dir,
      [&](const fs::path& tmp) {
        const bool tilted = opt.tilts_deg.size() > 1 || opt.tilts_deg[0] != 0.0;
        tbb::parallel_invoke(
            [&] {
              writePotentialMap(tmp, r.potential);
              writeContainers(tmp, r.containers);
              writeArrays(tmp, r, tilted);
            },
            [&] {
              m.heatmaps = writeHeatmaps(tmp, r.potential, r.viewpoints, r.strengths, tilted);
            });
        // Hashed in parallel, biggest first.
        std::vector<std::pair<uintmax_t, fs::path>> written;
        for (const auto& e : fs::directory_iterator(tmp))
          written.emplace_back(fs::file_size(e.path()), e.path());
        std::sort(written.rbegin(), written.rend());
        std::vector<std::string> hashes(written.size());
        tbb::parallel_for(size_t{0}, written.size(),
                          [&](size_t n) { hashes[n] = sha256File(written[n].second); });
        for (size_t n = 0; n < written.size(); ++n)
          m.files_sha256[written[n].second.filename().string()] = hashes[n];
        std::ofstream f(tmp / files::kManifest);
        f << bundle::toJson(m);
        finishWrite(f, tmp / files::kManifest);
        readBack(dir, tmp, read_back);
      },
      [](const fs::path& existing) { return bundle::isBundle(existing); });
  out.commit();
}

BakeResult bakeFiles(const BakeFiles& f, const Semantics& sem, const BakeOptions& o,
                     const ProgressFn& progress) {
  std::string why;
  if (!o.isValid(&why)) throw Error("invalid bake option: " + why);
  // Other ranks leave the output alone (rank 0's temporary is not theirs to judge stale).
  const bool writes = !f.shard || f.shard->rank == 0;
  if (writes)
    checkOutput(f.out, f.overwrite, [](const fs::path& p) { return bundle::isBundle(p); });
  if (o.backend == Backend::kCuda && !densebake::cudaAvailable(&why))
    throw Error("backend cuda: " + why, {"backend"});
  const auto t0 = std::chrono::steady_clock::now();
  std::string tree_type;
  const auto tree = readOctoMap(f.map, &tree_type);
  const VoxelMap map = VoxelMap::fromOcTree(*tree);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (f.on_map_loaded) f.on_map_loaded(map, load_s);
  BakeOptions opt = o;
  if (opt.start_positions_m.empty()) opt.start_positions_m = mapStartPositions(f.map);
  if (!opt.object.empty() && opt.prior_weights.empty() && sem.object_weights.count(opt.object))
    opt.prior_weights = sem.object_weights.at(opt.object);
  BakeResult r = bake(map, sem, opt, progress, f.shard);
  r.seconds["load_map"] = load_s;
  if (!r.complete || !writes) return r;
  bundle::Provenance provenance =
      bundle::provenanceFor(f.map, f.semantics, f.command, VANTAGE_VERSION);
  provenance.map_tree_type = tree_type;
  writeBundle(f.out, r, opt, provenance, f.overwrite, f.read_back);
  return r;
}

}  // namespace vantage
