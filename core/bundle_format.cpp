#include "vantage/core/bundle_format.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"
#include "vantage/core/memory.h"

namespace vantage::bundle {

namespace fs = std::filesystem;
using nlohmann::json;

namespace files {
std::string heatmap(int orientation, int yaw_deg, bool tilted, int tilt_deg) {
  std::ostringstream name;
  name << "heatmap_o" << std::setw(2) << std::setfill('0') << orientation << "_yaw" << std::setw(3)
       << yaw_deg;
  if (tilted) name << "_tilt" << tilt_deg;
  name << ".png";
  return name.str();
}
}  // namespace files

namespace {

constexpr const char* kFix = "; re-run vantage bake to make it";
/// manifest.json's hash of itself: the SHA-256 of the rest of it, dumped compactly (keys sorted,
/// numbers as nlohmann writes them: a stable text for a parsed value).
constexpr const char* kSelfHashKey = "manifest_sha256";
constexpr uint64_t kMaxManifestBytes = 64u << 20;

std::string selfHash(json root) {
  root.erase(kSelfHashKey);
  return sha256Hex(root.dump(-1, ' ', false, json::error_handler_t::replace));
}

/// A file name inside the bundle folder: no separator, not "." or "..", printable.
bool plainName(const std::string& name) {
  if (name.empty() || name.size() > 255 || name == "." || name == "..") return false;
  for (const char c : name)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20) return false;
  return true;
}

json parseManifest(const fs::path& dir) {
  const std::string text =
      readSmallFile(dir / files::kManifest, kMaxManifestBytes, "bundle manifest");
  return json::parse(text, nullptr, false);
}

json gridJson(const GridRecord& g, const char* cell_key) {
  return {{"width", g.width},
          {"height", g.height},
          {cell_key, g.cell_m},
          {"origin_m", {g.origin_x_m, g.origin_y_m}}};
}

/// Typed, validated access to the manifest's fields: a missing field or a wrong type names the
/// field's path and the folder, never nlohmann's own text.
class Reader {
 public:
  Reader(const json& root, const fs::path& dir) : root_(root), dir_(dir) {}

  const json& at(const std::string& path, json::value_t type) const {
    const json* node = &root_;
    std::string::size_type begin = 0;
    while (begin <= path.size()) {
      const auto end = std::min(path.find('.', begin), path.size());
      const std::string key = path.substr(begin, end - begin);
      if (!node->is_object() || !node->contains(key)) fail(path, "is missing");
      node = &(*node)[key];
      begin = end + 1;
    }
    const bool number = type == json::value_t::number_float;
    if (number ? !node->is_number() : node->type() != type) fail(path, "has the wrong type");
    return *node;
  }
  double number(const std::string& path) const {
    return at(path, json::value_t::number_float).get<double>();
  }
  int64_t integer(const std::string& path) const {
    const json& n = at(path, json::value_t::number_float);
    if (!n.is_number_integer()) fail(path, "is not a whole number");
    return n.get<int64_t>();
  }
  /// A whole number in [lo, hi], checked before it is narrowed.
  int32_t integer32(const std::string& path, int64_t lo, int64_t hi) const {
    const int64_t v = integer(path);
    if (v < lo || v > hi) fail(path, "must be " + std::to_string(lo) + " to " + std::to_string(hi));
    return static_cast<int32_t>(v);
  }
  std::string text(const std::string& path) const {
    return at(path, json::value_t::string).get<std::string>();
  }
  template <size_t N>
  std::array<double, N> numbers(const std::string& path) const {
    const json& a = at(path, json::value_t::array);
    if (a.size() != N) fail(path, "must hold " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) {
      if (!a[i].is_number()) fail(path, "must hold numbers");
      out[i] = a[i].get<double>();
    }
    return out;
  }
  GridRecord grid(const std::string& path, const char* cell_key) const {
    GridRecord g;
    g.width = integer32(path + ".width", 0, 1 << 20);
    g.height = integer32(path + ".height", 0, 1 << 20);
    g.cell_m = number(path + "." + cell_key);
    const auto o = numbers<2>(path + ".origin_m");
    g.origin_x_m = o[0];
    g.origin_y_m = o[1];
    if (g.width < 0 || g.height < 0 || !(g.cell_m > 0)) fail(path, "is not a valid grid");
    return g;
  }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Error(dir_.string() + ": manifest.json: '" + path + "' " + what + kFix);
  }

 private:
  const json& root_;
  const fs::path& dir_;
};

}  // namespace

Provenance provenanceFor(const fs::path& map, const fs::path& semantics,
                         std::vector<std::string> command, std::string tool_version) {
  Provenance p;
  p.tool_version = std::move(tool_version);
  p.command = std::move(command);
  p.created_utc = utcNow();
  // Absolute, so that a reader in another folder can still find the map (and its record).
  std::error_code ec;
  const fs::path where = fs::absolute(map, ec);
  p.map = {(ec ? map : where.lexically_normal()).string(), sha256File(map)};
  p.semantics = {semantics.string(), sha256File(semantics)};
  return p;
}

std::string toJson(const Manifest& m) {
  const auto& p = m.provenance;
  const auto& s = m.sizes;
  const auto& v = m.visibility;
  json options = json::parse(m.options_json, nullptr, false);
  if (!options.is_object()) throw Error("bundle manifest: the options record is not a JSON object");
  json coverage = json::parse(m.coverage_json, nullptr, false);
  if (!coverage.is_object())
    throw Error("bundle manifest: the coverage record is not a JSON object");
  const json j = {{"format", kFormatName},
                  {"format_version", kFormatVersion},
                  {"vantage_version", p.tool_version},
                  {"created_utc", p.created_utc},
                  {"command", p.command},
                  {"map",
                   {{"path", p.map.path},
                    {"sha256", p.map.sha256},
                    {"tree_type", p.map_tree_type},
                    {"resolution_m", m.map_resolution_m},
                    {"grid", {{"origin_m", m.map_grid_origin_m}, {"size", m.map_grid_size}}}}},
                  {"semantics", {{"path", p.semantics.path}, {"sha256", p.semantics.sha256}}},
                  {"options", options},
                  {"coverage", coverage},
                  {"units",
                   {{"lengths", "m"},
                    {"angles", "rad in .npy files, deg in options named _deg"},
                    {"strength", "fraction of the total container area"}}},
                  {"sizes",
                   {{"positions", s.positions},
                    {"orientations", s.orientations},
                    {"viewpoints", s.viewpoints},
                    {"targets", s.targets},
                    {"containers", s.containers},
                    {"visibility_nnz", s.visibility_nnz},
                    {"total_area_m2", s.total_area_m2},
                    {"viewpoint_grid", gridJson(s.viewpoint_grid, "stride_m")},
                    {"potential_map", gridJson(s.potential_map, "resolution_m")}}},
                  {"timings_s", m.timings_s},
                  {"floor_height_m", m.floor_height_m},
                  {"visibility_stats",
                   {{"backend", v.backend},
                    {"device", v.device},
                    {"tiles", v.tiles},
                    {"rays", v.rays},
                    {"pairs_in_range", v.pairs_in_range},
                    {"seconds", v.seconds},
                    {"rays_per_s", v.seconds > 0 ? static_cast<double>(v.rays) / v.seconds : 0.0}}},
                  {"heatmaps", m.heatmaps},
                  {"files_sha256", m.files_sha256}};
  // Sealed as it will be read back (strings with invalid UTF-8 are written with U+FFFD).
  json sealed = json::parse(j.dump(-1, ' ', false, json::error_handler_t::replace));
  sealed[kSelfHashKey] = selfHash(sealed);
  return sealed.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

namespace {

/// The folder's manifest.json parsed: a vantage bundle manifest of this format version.
json openManifest(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(dir.string() + ": bundle folder does not exist" + kFix);
  std::error_code exists;
  if (!fs::exists(dir / files::kManifest, exists))
    throw Error(dir.string() + ": not a bake bundle (no manifest.json)" + kFix);
  const json root = parseManifest(dir);
  // A model store (vantage train's folder, damaged or not) is not a bundle to re-bake.
  if ((root.is_object() && root.contains("vantage_model_store")) ||
      fs::exists(dir / "index.flann", exists) || fs::exists(dir / "signatures.npy", exists))
    throw Error(dir.string() +
                ": is a model store (vantage train's output), not a bake bundle; give the bundle "
                "vantage bake wrote, and the store to --models");
  if (root.is_discarded() || !root.is_object() || !root.contains("format") ||
      root["format"] != kFormatName)
    throw Error(dir.string() + ": manifest.json is not a vantage bundle manifest" + kFix);
  const Reader r(root, dir);
  const int64_t version = r.integer("format_version");
  if (version != kFormatVersion)
    throw Error(dir.string() + ": bundle format version " + std::to_string(version) +
                ", this vantage reads version " + std::to_string(kFormatVersion) +
                "; re-run vantage bake with this version");
  return root;
}

void readProvenance(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  auto& p = m.provenance;
  p.tool_version = r.text("vantage_version");
  p.created_utc = r.text("created_utc");
  for (const auto& c : r.at("command", json::value_t::array))
    p.command.push_back(c.is_string() ? c.get<std::string>() : c.dump());
  p.map = {r.text("map.path"), r.text("map.sha256")};
  p.map_tree_type = r.text("map.tree_type");
  p.semantics = {r.text("semantics.path"), r.text("semantics.sha256")};
}

/// The 3D map's resolution and grid.
void readMapGrid(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  m.map_resolution_m = r.number("map.resolution_m");
  m.map_grid_origin_m = r.numbers<3>("map.grid.origin_m");
  const auto size = r.numbers<3>("map.grid.size");
  for (int a = 0; a < 3; ++a) {
    if (!(size[a] >= 0 && size[a] <= (1 << 20) && size[a] == std::floor(size[a])))
      r.fail("map.grid.size", "must hold three whole numbers 0 to 2^20");
    m.map_grid_size[a] = static_cast<int32_t>(size[a]);
  }
  // The bake's voxels: a millimetre to a metre (OctoMaps are 1-20 cm).
  if (!(m.map_resolution_m >= 1e-3 && m.map_resolution_m <= 1))
    r.fail("map.resolution_m", "must be 0.001 to 1 m");
}

/// The bake's options as a record, the coverage record, the object and robot they name.
void readOptions(const json& root, const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  const json& options = r.at("options", json::value_t::object);
  m.options_json = options.dump();
  if (root.contains("coverage")) m.coverage_json = r.at("coverage", json::value_t::object).dump();
  auto optional_text = [&](const char* key) {
    return options.contains(key) && options[key].is_string() ? options[key].get<std::string>()
                                                             : std::string();
  };
  m.object = optional_text("object");
  m.robot = optional_text("robot");
}

/// The camera and its mount (the floor comes with the sizes).
void readCamera(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  auto& c = m.camera;
  c.camera.width_px = r.integer32("options.camera.width_px", 1, 16384);
  c.camera.height_px = r.integer32("options.camera.height_px", 1, 16384);
  c.camera.fx_px = r.number("options.camera.fx_px");
  c.camera.fy_px = r.number("options.camera.fy_px");
  c.camera.cx_px = r.number("options.camera.cx_px");
  c.camera.cy_px = r.number("options.camera.cy_px");
  c.camera.min_range_m = r.number("options.camera.min_range_m");
  c.camera.max_range_m = r.number("options.camera.max_range_m");
  if (c.camera.width_px < 1 || c.camera.height_px < 1 || c.camera.width_px > 16384 ||
      c.camera.height_px > 16384 || !(c.camera.fx_px > 0 && c.camera.fx_px < 1e6) ||
      !(c.camera.fy_px > 0 && c.camera.fy_px < 1e6) || !std::isfinite(c.camera.cx_px) ||
      !std::isfinite(c.camera.cy_px) || !(c.camera.min_range_m >= 0) ||
      !(c.camera.max_range_m > c.camera.min_range_m && c.camera.max_range_m < 1000))
    r.fail("options.camera", "is not a valid pinhole camera");
  c.height_m = r.number("options.camera_height_m");
  c.pitch_down_deg = r.number("options.camera_pitch_down_deg");
  if (!(c.height_m > 0 && c.height_m < 3)) r.fail("options.camera_height_m", "must be in (0, 3) m");
  if (!(std::abs(c.pitch_down_deg) < 90))
    r.fail("options.camera_pitch_down_deg", "must be in (-90, 90) degrees");
  c.tilts_deg.clear();
  for (const auto& t : r.at("options.tilts_deg", json::value_t::array)) {
    if (!t.is_number() || !(std::abs(c.pitch_down_deg + t.get<double>()) < 90))
      r.fail("options.tilts_deg", "must hold numbers that keep the pitch within ±90°");
    c.tilts_deg.push_back(t.get<double>());
  }
}

/// The sizes, each in range and consistent with the map grid.
void readSizes(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  auto& s = m.sizes;
  s.positions = r.integer("sizes.positions");
  s.orientations = r.integer("sizes.orientations");
  s.viewpoints = r.integer("sizes.viewpoints");
  s.targets = r.integer("sizes.targets");
  s.containers = r.integer("sizes.containers");
  s.visibility_nnz = r.integer("sizes.visibility_nnz");
  s.total_area_m2 = r.number("sizes.total_area_m2");
  s.viewpoint_grid = r.grid("sizes.viewpoint_grid", "stride_m");
  s.potential_map = r.grid("sizes.potential_map", "resolution_m");
  if (s.orientations < 1 || s.orientations > 64) r.fail("sizes.orientations", "must be 1 to 64");
  if (s.targets < 0) r.fail("sizes.targets", "must be ≥ 0");
  if (s.containers < 0) r.fail("sizes.containers", "must be ≥ 0");
  if (s.visibility_nnz < 0) r.fail("sizes.visibility_nnz", "must be ≥ 0");
  if (!(s.total_area_m2 >= 0 && s.total_area_m2 < 1e12))
    r.fail("sizes.total_area_m2", "must be a finite area ≥ 0");
  // The bake never makes a grid it could not hold (kMaxDenseVoxels).
  if (static_cast<double>(m.map_grid_size[0]) * m.map_grid_size[1] * m.map_grid_size[2] >
      kMaxDenseVoxels)
    r.fail("map.grid.size", "is larger than any map vantage bakes");
  if (s.positions < 0 || s.viewpoints != s.positions * s.orientations)
    r.fail("sizes.viewpoints", "is not positions × orientations");
}

/// The bake's timings, the floor, and the tilts against the orientations.
void readTimingsAndFloor(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  auto& c = m.camera;
  const auto& s = m.sizes;
  for (const auto& [phase, t] : r.at("timings_s", json::value_t::object).items())
    m.timings_s[phase] = t.is_number() ? t.get<double>() : 0.0;
  m.floor_height_m = r.number("floor_height_m");
  c.floor_height_m = m.floor_height_m;
  if (c.tilts_deg.empty() || static_cast<int64_t>(c.tilts_deg.size()) > s.orientations)
    r.fail("options.tilts_deg", "must list 1 to orientations tilts");
  m.yaws = r.integer32("options.yaws", 1, 64);
}

void readVisibilityStats(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  auto& v = m.visibility;
  v.backend = r.text("visibility_stats.backend");
  v.device = r.text("visibility_stats.device");
  v.tiles = r.integer32("visibility_stats.tiles", 0, 1 << 30);
  v.rays = r.integer("visibility_stats.rays");
  v.pairs_in_range = r.integer("visibility_stats.pairs_in_range");
  v.seconds = r.number("visibility_stats.seconds");
}

/// The heatmaps and the hashed files: plain file names inside the bundle.
void readFileLists(const Reader& r, Manifest* mp) {
  Manifest& m = *mp;
  for (const auto& h : r.at("heatmaps", json::value_t::array)) {
    if (!h.is_string() || !plainName(h.get<std::string>()))
      r.fail("heatmaps", "must list file names inside the bundle");
    m.heatmaps.push_back(h.get<std::string>());
  }
  for (const auto& [name, hash] : r.at("files_sha256", json::value_t::object).items()) {
    if (!hash.is_string()) r.fail("files_sha256." + name, "is not a hash");
    // A listed name must be a plain file name inside the folder.
    if (!plainName(name))
      r.fail("files_sha256", "names a file outside the bundle ('" + printable(name) + "')");
    m.files_sha256[name] = hash.get<std::string>();
  }
}

}  // namespace

Manifest readManifest(const fs::path& dir) {
  const json root = openManifest(dir);
  const Reader r(root, dir);
  Manifest m;
  readProvenance(r, &m);
  readMapGrid(r, &m);
  readOptions(root, r, &m);
  readCamera(r, &m);
  readSizes(r, &m);
  readTimingsAndFloor(r, &m);
  readVisibilityStats(r, &m);
  readFileLists(r, &m);
  return m;
}

void checkDerived(const fs::path& dir, const Manifest& m) {
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw Error(dir.string() + ": manifest.json: '" + key + "' " + what + kFix);
  };
  const auto& s = m.sizes;
  // Derived sizes agree with what they derive from: the area is the cells' (each r × r), the
  // viewpoint grid a whole multiple of the map's cells, the potential map on the map's cells.
  const double cell_m2 = m.map_resolution_m * m.map_resolution_m;
  if (std::abs(s.total_area_m2 - static_cast<double>(s.targets) * cell_m2) >
      1e-6 * std::max(1.0, s.total_area_m2))
    fail("sizes.total_area_m2", "is not sizes.targets × map.resolution_m² (" +
                                    std::to_string(static_cast<double>(s.targets) * cell_m2) +
                                    " m²)");
  const double stride = s.viewpoint_grid.cell_m / m.map_resolution_m;
  if (!(stride >= 1 - 1e-6 && std::abs(stride - std::round(stride)) < 1e-6))
    fail("sizes.viewpoint_grid.stride_m", "must be a whole multiple of map.resolution_m");
  if (!(s.potential_map.cell_m > 0 && s.potential_map.cell_m <= s.viewpoint_grid.cell_m + 1e-9))
    fail("sizes.potential_map.resolution_m", "must be > 0 and at most the viewpoint stride");
  const double z0 = m.map_grid_origin_m[2] - m.map_resolution_m;
  const double z1 = m.map_grid_origin_m[2] + (m.map_grid_size[2] + 1) * m.map_resolution_m;
  if (!(m.floor_height_m >= z0 && m.floor_height_m <= z1))
    fail("floor_height_m", "must lie within the map's heights (" + std::to_string(z0) + " to " +
                               std::to_string(z1) + " m)");
  if (static_cast<int64_t>(m.yaws) * static_cast<int64_t>(m.camera.tilts_deg.size()) !=
      s.orientations)
    fail("sizes.orientations", "is not options.yaws × the number of options.tilts_deg");
}

std::vector<std::string> damagedFiles(const fs::path& dir, const Manifest& m) {
  std::vector<std::string> problems;
  std::error_code ec;
  const json root = parseManifest(dir);
  if (!root.is_object() || !root.contains(kSelfHashKey) || !root[kSelfHashKey].is_string())
    problems.push_back(std::string(files::kManifest) + " has no hash of its own");
  else if (root[kSelfHashKey].get<std::string>() != selfHash(root))
    problems.push_back(std::string(files::kManifest) + " was modified");
  // Every file a reader uses must be covered: a manifest that lists fewer hashes covers less.
  for (const char* name :
       {files::kPotentialYaml, files::kPotentialPgm, files::kLabels, files::kContainers,
        files::kViewpoints, files::kTargets, files::kStrength, files::kStrengthFused,
        files::kVOffsets, files::kVRows, files::kVtOffsets, files::kVtRows})
    if (!m.files_sha256.count(name))
      problems.push_back(std::string(name) + " has no hash in manifest.json");
  for (const auto& name : m.heatmaps)
    if (!m.files_sha256.count(name)) problems.push_back(name + " has no hash in manifest.json");
  for (const auto& [name, hash] : m.files_sha256) {
    const fs::file_status st = fs::symlink_status(dir / name, ec);
    if (fs::is_directory(st))
      problems.push_back(name + " is a folder, not a file");
    else if (fs::exists(st) && !fs::is_regular_file(fs::status(dir / name, ec)))
      problems.push_back(name + " is not a regular file (a FIFO, device or dangling link)");
    else if (!fs::exists(st))
      problems.push_back(name + " is missing");
    else if (sha256File(dir / name) != hash)
      problems.push_back(name + " was modified");
  }
  return problems;
}

namespace {

/// Whether (x, y) lies inside the polygon or within `slack` of its edges.
bool nearPolygon(const std::vector<std::array<double, 2>>& poly, double x, double y, double slack) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0])
      inside = !inside;
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0 ? std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
    const double ex = a[0] + t * dx - x, ey = a[1] + t * dy - y;
    if (ex * ex + ey * ey <= slack * slack) return true;
  }
  return inside;
}

}  // namespace

std::vector<std::string> checkContainers(const fs::path& dir, const Manifest& m,
                                         const float* targets) {
  const fs::path path = dir / files::kContainers;
  const auto fail = [&](const std::string& what) {
    throw Error(path.string() + ": " + what + kFix);
  };
  const json root =
      json::parse(readSmallFile(path, kMaxManifestBytes, "container list"), nullptr, false);
  if (!root.is_object() || !root.contains("containers") || !root["containers"].is_array())
    fail("is not a container list (an object with a \"containers\" list)");
  const json& list = root["containers"];
  if (static_cast<int64_t>(list.size()) != m.sizes.containers)
    fail("lists " + std::to_string(list.size()) + " containers, the manifest " +
         std::to_string(m.sizes.containers));
  std::vector<bool> seen(list.size() + 1, false);
  std::vector<std::string> classes(list.size());
  double area_sum = 0;
  std::vector<std::vector<std::array<double, 2>>> outlines(list.size() + 1);
  for (size_t k = 0; k < list.size(); ++k) {
    const json& c = list[k];
    const std::string where = "container " + std::to_string(k + 1);
    const auto whole = [&](const char* key, int64_t lo, int64_t hi) {
      if (!c.is_object() || !c.contains(key) || !c[key].is_number_integer() ||
          c[key].get<int64_t>() < lo || c[key].get<int64_t>() > hi)
        fail(where + ": '" + key + "' must be a whole number " + std::to_string(lo) + " to " +
             std::to_string(hi));
      return c[key].get<int64_t>();
    };
    const auto finite = [&](const char* key) {
      if (!c.contains(key) || !c[key].is_number() || !std::isfinite(c[key].get<double>()) ||
          c[key].get<double>() < 0)
        fail(where + ": '" + key + "' must be a finite number ≥ 0");
    };
    const int64_t id = whole("id", 1, m.sizes.containers);
    if (seen[static_cast<size_t>(id)])
      fail(where + ": id " + std::to_string(id) + " is used twice");
    seen[static_cast<size_t>(id)] = true;
    const int64_t first = whole("first_target", 0, m.sizes.targets);
    const int64_t cells = whole("cells", 0, m.sizes.targets - first);
    finite("area_m2");
    finite("height_m");
    // Derived from the cells: the area is their count × r², each lies inside the outline.
    const double cell_m2 = m.map_resolution_m * m.map_resolution_m;
    const double area = c["area_m2"].get<double>();
    area_sum += area;
    if (std::abs(area - static_cast<double>(cells) * cell_m2) > 1e-6 * std::max(1.0, area))
      fail(where + ": 'area_m2' " + std::to_string(area) + " is not its " + std::to_string(cells) +
           " cells × map.resolution_m²");
    if (c.contains("outline_m")) {
      std::vector<std::array<double, 2>>& poly = outlines[static_cast<size_t>(id)];
      const json& o = c["outline_m"];
      if (o.is_array())
        for (const json& q : o)
          if (q.is_array() && q.size() == 2 && q[0].is_number() && q[1].is_number() &&
              std::isfinite(q[0].get<double>()) && std::isfinite(q[1].get<double>()))
            poly.push_back({q[0].get<double>(), q[1].get<double>()});
      if (!o.is_array() || poly.size() != o.size() || (cells > 0 && poly.size() < 3))
        fail(where + ": 'outline_m' must be a list of [x, y] points (3 or more)");
    }
    if (!c.contains("name") || !c["name"].is_string()) fail(where + ": 'name' must be text");
    if (c.contains("class")) {
      if (!c["class"].is_string()) fail(where + ": 'class' must be text");
      classes[static_cast<size_t>(id - 1)] = c["class"].get<std::string>();
    }
  }
  // Each cell (targets' rows: x, y, z, container id, ids checked already) inside its outline,
  // and a container's height its cells' median top above the floor (the bake's definition).
  std::vector<std::vector<double>> tops(list.size() + 1);
  for (int64_t t = 0; targets && t < m.sizes.targets; ++t) {
    const float* row = targets + 4 * t;
    const auto id = static_cast<size_t>(row[3]);
    if (id < outlines.size() && !outlines[id].empty() &&
        !nearPolygon(outlines[id], row[0], row[1], 1.5 * m.map_resolution_m))
      fail("container " + std::to_string(id) + ": cell " + std::to_string(t) +
           " lies outside its outline");
    if (id < tops.size()) tops[id].push_back(static_cast<double>(row[2]) - m.floor_height_m);
  }
  for (size_t k = 0; targets && k < list.size(); ++k) {
    const auto id = static_cast<size_t>(list[k]["id"].get<int64_t>());
    std::vector<double>& z = tops[id];
    if (z.empty()) continue;
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    const double median = z[z.size() / 2], height = list[k]["height_m"].get<double>();
    if (!(std::abs(median - height) <= 1e-3))
      fail("container " + std::to_string(id) + ": its cells' median height above the floor is " +
           std::to_string(median) + " m, not its 'height_m' " + std::to_string(height) + " m");
  }
  if (std::abs(area_sum - m.sizes.total_area_m2) > 1e-6 * std::max(1.0, area_sum))
    fail("its areas add up to " + std::to_string(area_sum) + " m², not the manifest's " +
         std::to_string(m.sizes.total_area_m2));
  return classes;
}

bool isBundle(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / files::kManifest, ec) ||
      fs::file_size(dir / files::kManifest, ec) > kMaxManifestBytes)
    return false;
  std::ifstream in(dir / files::kManifest);
  if (!in) return false;
  const json root = json::parse(in, nullptr, false);
  return !root.is_discarded() && root.is_object() && root.contains("format") &&
         root["format"] == kFormatName;
}

}  // namespace vantage::bundle
