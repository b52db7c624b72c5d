// vantage info FILE: describes a world (.yaml/.world/.sdf) or a map (.bt/.ot).
#include <octomap/OcTree.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

#include "commands.h"
#include "vantage/config/config.h"
#include "vantage/core/bundle_format.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/perception/recognize.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/bundle.h"

namespace vantage::cli {

namespace fs = std::filesystem;

namespace {

// Records beside the outputs (MAP.bt.json, coverage, a store's evaluation) are free-form JSON
// anyone may have edited: read a field only when it has the type, never with json::value().
std::string text(const nlohmann::json& o, const char* key) {
  return o.is_object() && o.contains(key) && o[key].is_string()
             ? printable(o[key].get<std::string>())
             : std::string("?");
}
double number(const nlohmann::json& o, const char* key, double otherwise = 0) {
  return o.is_object() && o.contains(key) && o[key].is_number() ? o[key].get<double>() : otherwise;
}

struct InfoArgs {
  std::string file;
  std::vector<std::string> model_path;
  bool json = false;
};

nlohmann::json aabbJson(const Aabb& b) {
  return {{"min_m", {b.min.x(), b.min.y(), b.min.z()}},
          {"max_m", {b.max.x(), b.max.y(), b.max.z()}}};
}

bool isSupportClass(const std::string& c) {
  return c == "table" || c == "desk" || c == "counter" || c == "cabinet" || c == "shelf";
}

int worldInfo(const InfoArgs& a) {
  SdfOptions sdf;
  for (const auto& p : a.model_path) sdf.model_path.emplace_back(p);
  const World w = loadWorld(a.file, sdf);
  std::map<std::string, int> per_class;
  for (const auto& o : w.objects) per_class[o.cls]++;
  const Aabb b = w.bounds();
  nlohmann::json j = {{"kind", "world"},
                      {"file", a.file},
                      {"name", w.name},
                      {"objects", w.objects.size()},
                      {"triangles", w.mesh.triangles.size()},
                      {"bounds", aabbJson(b)},
                      {"classes", per_class},
                      {"warnings", w.warnings}};
  for (const auto& p : w.skipped)
    j["skipped"].push_back({{"name", p.name}, {"where", p.where}, {"reason", p.reason}});
  for (const auto& [name, p] : w.start_poses) j["start_poses"][name] = {p.x_m, p.y_m, p.yaw_rad};
  for (const auto& pl : w.planes) j["planes"].push_back({{"name", pl.name}, {"z_m", pl.z_m}});
  for (const auto& o : w.objects)
    if (isSupportClass(o.cls))
      j["support_surfaces"].push_back({{"name", o.name},
                                       {"class", o.cls},
                                       {"top_m", o.bounds.max.z()},
                                       {"bounds", aabbJson(o.bounds)}});
  if (a.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "world " << w.name << " (" << a.file << ")\n"
            << "  objects    " << w.objects.size() << ", " << w.mesh.triangles.size()
            << " triangles\n"
            << "  bounds     x " << b.min.x() << " .. " << b.max.x() << ", y " << b.min.y()
            << " .. " << b.max.y() << ", z " << b.min.z() << " .. " << b.max.z() << " m ("
            << b.max.x() - b.min.x() << " x " << b.max.y() - b.min.y() << " m)\n"
            << "  classes   ";
  for (const auto& [c, n] : per_class) std::cout << " " << c << ":" << n;
  std::cout << "\n";
  for (const auto& pl : w.planes)
    std::cout << "  plane      " << pl.name << " z = " << pl.z_m << " m\n";
  for (const auto& o : w.objects)
    if (isSupportClass(o.cls))
      std::cout << "  " << std::left << std::setw(10) << o.cls << " " << std::setw(28) << o.name
                << std::right << " top " << o.bounds.max.z() << " m, "
                << o.bounds.max.x() - o.bounds.min.x() << " x "
                << o.bounds.max.y() - o.bounds.min.y() << " m at ("
                << (o.bounds.min.x() + o.bounds.max.x()) / 2 << ", "
                << (o.bounds.min.y() + o.bounds.max.y()) / 2 << ")\n";
  for (const auto& [name, p] : w.start_poses)
    std::cout << "  start " << name << "    (" << p.x_m << ", " << p.y_m << "), yaw " << p.yaw_rad
              << " rad\n";
  for (const auto& warn : w.warnings) std::cout << "  warning    " << warn << "\n";
  return 0;
}

int mapInfo(const InfoArgs& a) {
  std::string type;
  const auto tree = readOctoMap(a.file, &type);
  MapStats s = computeMapStats(*tree);
  s.tree_type = type;
  s.file_bytes = fs::file_size(a.file);
  const MapRecord record = readMapRecord(a.file);
  if (!record.problem.empty()) std::cerr << "vantage: warning: " << record.problem << "\n";
  nlohmann::json prov;
  if (!record.json.empty()) prov = nlohmann::json::parse(record.json, nullptr, false);
  const int64_t known = s.occupied_voxels + s.free_voxels;
  const int64_t total = known + s.unknown_voxels;
  nlohmann::json j = config::toJson(s);
  j["kind"] = "map";
  j["file"] = a.file;
  j["tree_type"] = s.tree_type;
  j["file_bytes"] = s.file_bytes;
  if (!prov.is_discarded() && !prov.is_null()) j["provenance"] = prov;
  if (a.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  auto pct = [&](int64_t n) { return total ? 100.0 * static_cast<double>(n) / total : 0.0; };
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "map " << a.file << " (" << s.tree_type << ", " << s.file_bytes / 1024.0 << " KiB)\n"
            << "  resolution " << s.resolution_m << " m\n"
            << "  bounds     x " << s.min_m[0] << " .. " << s.max_m[0] << ", y " << s.min_m[1]
            << " .. " << s.max_m[1] << ", z " << s.min_m[2] << " .. " << s.max_m[2] << " m\n"
            << "  voxels     occupied " << s.occupied_voxels << " (" << std::setprecision(1)
            << pct(s.occupied_voxels) << "%), free " << s.free_voxels << " (" << pct(s.free_voxels)
            << "%), unknown " << s.unknown_voxels << " (" << pct(s.unknown_voxels)
            << "%) of the bounding box\n"
            << "  tree       " << s.nodes << " nodes (" << s.occupied_leaves << " occupied, "
            << s.free_leaves << " free leaves), " << std::setprecision(2)
            << s.memory_bytes / (1024.0 * 1024.0) << " MiB in memory\n";
  if (j.contains("provenance") && prov.contains("world"))
    std::cout << "  made from  " << text(prov["world"], "path") << " by '"
              << printable(prov.contains("command")
                               ? prov["command"].dump(-1, ' ', false,
                                                      nlohmann::json::error_handler_t::replace)
                               : "?",
                           400)
              << "' at " << text(prov, "created_utc") << "\n";
  return 0;
}

int bundleInfo(const InfoArgs& a) {
  const fs::path dir(a.file);
  const bundle::Manifest m = bundle::readManifest(dir);
  const std::vector<std::string> damaged = bundle::damagedFiles(dir, m);
  if (!damaged.empty()) {
    std::string list;
    for (const auto& p : damaged) list += (list.empty() ? "" : ", ") + p;
    throw Error(a.file + ": bundle is damaged (" + list + "); re-run vantage bake");
  }
  // What plan and sim check before they use it: shapes, index ranges, V against Vᵀ.
  BundleLoadOptions validate;
  validate.verify_hashes = false;  // just done, with the full list
  const Bundle b = Bundle::load(dir, validate);
  if (a.json) {
    std::ifstream in(dir / bundle::files::kManifest);
    std::cout << in.rdbuf();
    return 0;
  }
  const auto& sz = m.sizes;
  const auto& map = m.provenance.map;
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "bundle " << a.file << " (format " << bundle::kFormatVersion << ", all "
            << m.files_sha256.size() << " files match their hashes)\n"
            << "  map        " << map.path << " (sha256 " << map.sha256.substr(0, 12) << "…, "
            << m.map_resolution_m << " m)\n"
            << "  semantics  " << m.provenance.semantics.path
            << (m.object.empty() ? "" : ", object " + m.object) << "\n"
            << "  containers " << sz.containers << ", " << sz.total_area_m2 << " m², " << sz.targets
            << " cells\n"
            << "  viewpoints " << sz.positions << " positions x " << sz.orientations
            << " orientations = " << sz.viewpoints << "\n"
            << "  V          " << sz.visibility_nnz << " non-zeros (backend "
            << m.visibility.backend << "); V and Vᵀ packed in " << std::setprecision(1)
            << (b.visibility().byteSize() + b.visibilityT().byteSize()) / 1048576.0
            << " MiB, plain CSR would take "
            << (8.0 * (sz.viewpoints + sz.targets + 2) + 8.0 * sz.visibility_nnz) / 1048576.0
            << " MiB\n"
            << std::setprecision(2) << "  timings    ";
  for (const auto& [phase, s] : m.timings_s) std::cout << phase << " " << s << " s  ";
  std::cout << "\n  heatmaps   " << (dir / bundle::files::kHeatmapFused).string() << " (+"
            << (m.heatmaps.empty() ? 0 : m.heatmaps.size() - 1) << " per orientation)\n";
  if (!m.robot.empty()) std::cout << "  robot      " << m.robot << "\n";
  // The coverage record is free-form JSON (written by the bake): read defensively.
  const nlohmann::json c = nlohmann::json::parse(m.coverage_json, nullptr, false);
  if (c.is_object() && c.contains("ceiling") && c["ceiling"].is_number()) {
    std::cout << "  coverage   ceiling " << std::setprecision(1) << 100 * number(c, "ceiling", 0)
              << "% of the container area, seen from " << text(c, "reachable_region") << "\n";
    if (c.contains("unseen") && c["unseen"].is_object())
      for (const auto& [cause, v] : c["unseen"].items())
        if (v.is_object() && number(v, "cells", 0) > 0)
          std::cout << "             never seen, " << printable(cause) << ": "
                    << std::setprecision(2) << number(v, "area_m2", 0) << " m²\n";
    if (c.contains("containers") && c["containers"].is_array())
      for (const auto& k : c["containers"])
        if (k.is_object() && number(k, "ceiling", 1) < 0.999)
          std::cout << "             " << text(k, "name") << " (" << text(k, "class")
                    << "): " << std::setprecision(0) << 100 * number(k, "ceiling", 1)
                    << "% can be seen\n";
  } else {
    std::cout << "  coverage   not recorded (baked before vantage reported it; re-bake)\n";
  }
  return 0;
}

/// A model store (vantage train): loaded and checked as recognize would, then summarised.
int storeInfo(const InfoArgs& a) {
  const ModelStore store = ModelStore::load(a.file);
  const fs::path dir(a.file);
  if (a.json) {
    std::ifstream in(dir / "manifest.json");
    std::cout << in.rdbuf();
    return 0;
  }
  const ModelStoreInfo& info = store.info();
  std::vector<int64_t> per_class(info.classes.size(), 0);
  for (int64_t i = 0; i < store.size(); ++i) ++per_class[static_cast<size_t>(store.label(i))];
  std::cout << "model store " << a.file << " (VFH " << kVfhBins
            << " bins, χ² metric, FLANN single kd-tree with " << info.index_leaf_size
            << " signatures per leaf; every file matches its hash)\n"
            << "  signatures " << store.size() << " from " << info.objects.size()
            << " objects\n  classes   ";
  for (size_t c = 0; c < info.classes.size(); ++c)
    std::cout << " " << info.classes[c] << " (" << per_class[c] << ")";
  std::cout << "\n  K          " << info.k << " (" << info.k_source << ")\n"
            << "  unknown    nearest χ² above " << std::fixed << std::setprecision(1)
            << info.unknown_distance << " (" << info.unknown_rule << ")\n";
  const nlohmann::json m =
      nlohmann::json::parse(std::ifstream(dir / "manifest.json"), nullptr, false);
  if (m.is_object() && m.contains("evaluation") && m["evaluation"].is_object()) {
    const auto& e = m["evaluation"];
    std::cout << "  tested     " << number(e, "scenes") << " scenes, "
              << number(e, "objects_segmented") << " of " << number(e, "objects_visible")
              << " visible objects segmented, accuracy " << std::setprecision(3)
              << number(e, "accuracy_at_k") << " at K (confusion.md, pr_curves.png)\n";
  }
  return 0;
}

}  // namespace

Run addInfoCommand(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* c = app.add_subcommand(
      "info",
      "Describe a world (.yaml/.world/.sdf: objects, classes, table tops, start poses), "
      "a map (.bt/.ot: resolution, bounds, occupied/free/unknown voxels, memory), a "
      "bake bundle (folder: sizes, timings; checks every file against its hash) or a model "
      "store (folder: classes, signatures, K, test accuracy; checked the same way).");
  c->add_option("file", a->file, "world, map, bundle or model store")->required();
  c->add_option("--model-path", a->model_path, "folder holding Gazebo models (repeatable)")
      ->check(folderValidator());
  c->add_flag("--json", a->json, "print JSON instead of text");
  return [a]() {
    std::error_code ec;
    if (fs::is_directory(a->file, ec))
      // A store's files with a damaged manifest are still a store: its reader says what is wrong.
      return ModelStore::isStore(a->file) || fs::exists(fs::path(a->file) / "index.flann", ec)
                 ? storeInfo(*a)
                 : bundleInfo(*a);
    std::string ext = fs::path(a->file).extension().string();
    if (ext == ".bt" || ext == ".ot") return mapInfo(*a);
    if (ext == ".yaml" || ext == ".yml" || ext == ".world" || ext == ".sdf") return worldInfo(*a);
    if (!fs::exists(a->file, ec)) throw Error(a->file + ": does not exist");
    throw Error(a->file + ": unknown file type '" + ext +
                "'; vantage info reads worlds (.yaml/.world/.sdf) and maps (.bt/.ot)");
  };
}

}  // namespace vantage::cli
