#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "commands.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"

namespace vantage::cli {

namespace {
std::vector<std::string> g_command_line;

/// Comma-separated finite numbers ("1,2.5,-3"); false on anything else (a trailing comma too).
bool parseNumberList(const std::string& text, std::vector<double>* v) {
  std::stringstream ss(text);
  std::string item;
  if (text.empty() || text.back() == ',') return false;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v->push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v->back())) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return true;
}

}  // namespace

const std::vector<std::string>& commandLine() { return g_command_line; }

std::vector<uint8_t> readExploredMask(const std::string& path, int64_t cells) {
  const NpyArray a = readNpy(path);
  if (a.dtype != "|u1" || a.count() != cells)
    throw Error(path + ": explored mask must be a uint8 .npy of " + std::to_string(cells) +
                " cells (this bundle's), got " + a.dtype + " with " + std::to_string(a.count()));
  return std::vector<uint8_t>(a.data.begin(), a.data.end());
}

void checkMaskOutput(const std::string& path, int64_t cells, bool force) {
  if (path.empty()) return;
  std::error_code ec;
  bool ours = false;
  if (std::filesystem::is_regular_file(path, ec)) try {
      readExploredMask(path, cells);
      ours = true;
    } catch (const Error&) {
    }
  checkFileOutput(path, force || ours, file_kind::kNpy);
}

Pose2 parsePoseArg(const std::string& text, const std::string& flag, bool yaw_optional) {
  std::vector<double> v;
  const bool ok = parseNumberList(text, &v);
  if (!ok || v.size() > 3 || v.size() < (yaw_optional ? 2u : 3u))
    throw Error(flag + " '" + text + "': expected " + (yaw_optional ? "X,Y or " : "") +
                "X,Y,YAW (metres, metres, radians)");
  // Any yaw is an angle, but one beyond a few turns is a mistake (and loses its precision).
  if (v.size() == 3 && !(std::abs(v[2]) <= 100))
    throw Error(flag + " '" + text + "': YAW must be in radians, within ±100");
  return Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

std::vector<std::array<double, 2>> parsePolygonArg(const std::string& text,
                                                   const std::string& flag) {
  const std::string expected =
      flag + " '" + text + "': expected X,Y;X,Y;X,Y (at least 3 corners, metres)";
  std::vector<std::array<double, 2>> poly;
  if (text.empty() || text.back() == ';') throw Error(expected);
  std::stringstream ss(text);
  std::string corner;
  while (std::getline(ss, corner, ';')) {
    std::vector<double> v;
    if (!parseNumberList(corner, &v) || v.size() != 2) throw Error(expected);
    poly.push_back({v[0], v[1]});
  }
  if (poly.size() < 3) throw Error(expected);
  return poly;
}

Aabb parseBounds(const std::string& text) {
  std::vector<double> v;
  const bool ok = parseNumberList(text, &v);
  if (!ok || v.size() != 6 || !(v[0] < v[3] && v[1] < v[4] && v[2] < v[5]))
    throw Error("--bounds '" + text +
                "': expected XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX in metres, each minimum below its "
                "maximum");
  Aabb b;
  b.min = Eigen::Vector3d(v[0], v[1], v[2]);
  b.max = Eigen::Vector3d(v[3], v[4], v[5]);
  return b;
}

void setCommandLine(int argc, char** argv) { g_command_line.assign(argv, argv + argc); }

namespace {

YAML::Node loadYaml(const std::string& path, const char* what) {
  // A regular file of a sane size first: a folder or a FIFO never reaches the YAML reader.
  const std::string text = readSmallFile(path, 64u << 20, what);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": invalid YAML: " + e.msg);
  }
}

std::string where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

/// Strict section reader: every key must have a setter; a wrong type names file, line and key.
using Setter = std::function<void(const YAML::Node&)>;
void readSection(const std::string& path, const YAML::Node& section, const std::string& prefix,
                 const std::map<std::string, Setter>& setters) {
  if (!section.IsMap()) throw Error(where(path, section) + ": '" + prefix + "' must be a mapping");
  for (const auto& kv : section) {
    if (!kv.first.IsScalar())
      throw Error(where(path, kv.first) + ": a key of '" + prefix + "' is not a name");
    const std::string key = kv.first.Scalar();
    auto it = setters.find(key);
    if (it == setters.end()) {
      std::string list;
      for (const auto& [k, _] : setters) list += (list.empty() ? "" : ", ") + k;
      throw Error(where(path, kv.first) + ": unknown key '" + prefix + "." + key +
                  "' (allowed: " + list + ")");
    }
    try {
      it->second(kv.second);
    } catch (const YAML::Exception&) {  // a wrong type (BadConversion) or shape (InvalidNode)
      throw Error(where(path, kv.second) + ": '" + prefix + "." + key + "' has the wrong type ('" +
                  (kv.second.IsScalar() ? kv.second.Scalar() : std::string("a list or mapping")) +
                  "')");
    }
  }
}

template <typename T>
Setter to(T* field) {
  return [field](const YAML::Node& n) { *field = n.as<T>(); };
}

/// The pinhole camera's keys (a bake config's camera: and a robot profile's camera:).
std::map<std::string, Setter> cameraSetters(kernels::PinholeCamera* c) {
  return {{"width_px", to(&c->width_px)},
          {"height_px", to(&c->height_px)},
          {"fx_px", to(&c->fx_px)},
          {"fy_px", to(&c->fy_px)},
          {"cx_px", to(&c->cx_px)},
          {"cy_px", to(&c->cy_px)},
          {"min_range_m", to(&c->min_range_m)},
          {"max_range_m", to(&c->max_range_m)}};
}

}  // namespace

void applyMapConfig(const std::string& path, MapOptions* o) {
  const YAML::Node root = loadYaml(path, "config file");
  if (!root.IsMap())
    throw Error(path + ": a config must be a YAML mapping of sections (map: ..., bake: ...)");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key != "map" && key != "bake")
      throw Error(where(path, kv.first) + ": unknown config section '" + key +
                  "' (use map: and bake:)");
  }
  if (!root["map"]) return;
  readSection(path, root["map"], "map",
              {{"resolution_m", to(&o->resolution_m)},
               {"scan_stride_m", to(&o->scan_stride_m)},
               {"sensor_heights_m", to(&o->sensor_heights_m)},
               {"angular_step_deg", to(&o->angular_step_deg)},
               {"max_range_m", to(&o->max_range_m)},
               {"robot_radius_m", to(&o->robot_radius_m)},
               {"floor_max_height_m", to(&o->floor_max_height_m)},
               {"body_min_height_m", to(&o->body_min_height_m)},
               {"margin_m", to(&o->margin_m)},
               {"insertion", to(&o->insertion)},
               {"seed", to(&o->seed)}});
}

void applyBakeConfig(const std::string& path, BakeOptions* o) {
  const YAML::Node root = loadYaml(path, "config file");
  if (!root.IsMap())
    throw Error(path + ": a config must be a YAML mapping of sections (map: ..., bake: ...)");
  if (!root["bake"]) return;
  auto& c = o->camera;
  readSection(
      path, root["bake"], "bake",
      {{"resolution_m", to(&o->expected_resolution_m)},
       {"camera",
        [&](const YAML::Node& n) { readSection(path, n, "bake.camera", cameraSetters(&c)); }},
       {"camera_height_m", to(&o->camera_height_m)},
       {"floor_height_m", to(&o->floor_height_m)},
       {"camera_pitch_down_deg", to(&o->camera_pitch_down_deg)},
       {"tilts_deg", to(&o->tilts_deg)},
       {"yaws", to(&o->yaws)},
       {"viewpoint_stride_m", to(&o->viewpoint_stride_m)},
       {"robot_radius_m", to(&o->robot_radius_m)},
       {"obstacle_min_height_m", to(&o->obstacle_min_height_m)},
       {"obstacle_max_height_m", to(&o->obstacle_max_height_m)},
       {"unknown_occludes", to(&o->unknown_occludes)},
       {"backend", [&](const YAML::Node& n) { o->backend = parseBackend(n.as<std::string>()); }},
       {"min_incidence_deg", to(&o->min_incidence_deg)},
       {"pixel_step", to(&o->pixel_step)},
       {"device_memory_mb", to(&o->device_memory_mb)}});
}

std::vector<std::string> builtinRobots() {
  std::vector<std::string> names;
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::path(VANTAGE_SOURCE_DIR) / "maps" / "robots";
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

RobotProfile loadRobotProfile(const std::string& name_or_file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path file(name_or_file);
  const bool is_name = name_or_file.find('/') == std::string::npos &&
                       fs::path(name_or_file).extension() != ".yaml" &&
                       fs::path(name_or_file).extension() != ".yml";
  if (is_name) {
    file = fs::path(VANTAGE_SOURCE_DIR) / "maps" / "robots" / (name_or_file + ".yaml");
    if (!fs::is_regular_file(file, ec)) {
      std::string list;
      for (const auto& n : builtinRobots()) list += (list.empty() ? "" : ", ") + n;
      throw Error("--robot " + name_or_file + ": no such built-in robot profile (built in: " +
                  list + "); or give a profile file (see maps/robots/README.md)");
    }
  } else if (!fs::is_regular_file(file, ec)) {
    throw Error(name_or_file + ": robot profile does not exist or is not a file");
  }
  const std::string path = file.string();
  const YAML::Node root = loadYaml(path, "robot profile");
  if (!root.IsMap()) throw Error(path + ": a robot profile must be a YAML mapping");
  RobotProfile r;
  r.file = path;
  r.sha256 = sha256File(file);
  r.name = file.stem().string();
  std::string version;
  auto& c = r.camera;
  auto& m = r.motion;
  readSection(path, root, "robot",
              {{"vantage_robot", to(&version)},
               {"name", to(&r.name)},
               {"description", to(&r.description)},
               {"camera",
                [&](const YAML::Node& n) {
                  auto setters = cameraSetters(&c);
                  setters["model"] = [](const YAML::Node&) {};  // a description, for people
                  readSection(path, n, "camera", setters);
                }},
               {"mount",
                [&](const YAML::Node& n) {
                  readSection(path, n, "mount",
                              {{"height_m", to(&r.camera_height_m)},
                               {"pitch_down_deg", to(&r.camera_pitch_down_deg)},
                               {"tilts_deg", to(&r.tilts_deg)},
                               {"tilt_speed_radps", to(&m.tilt_radps)}});
                }},
               {"base",
                [&](const YAML::Node& n) {
                  readSection(path, n, "base",
                              {{"radius_m", to(&r.robot_radius_m)},
                               {"linear_speed_mps", to(&m.v_lin_mps)},
                               {"angular_speed_radps", to(&m.omega_radps)}});
                }},
               {"dwell_s", to(&m.t_dwell_s)}});
  if (version != "1")
    throw Error(path + ": 'vantage_robot: 1' must name the profile format (got '" + version + "')");
  for (const char* key : {"mount", "base"})
    if (!root[key]) throw Error(path + ": the profile has no '" + key + ":' section");
  std::string why;
  BakeOptions check;
  r.applyTo(&check);
  if (!check.isValid(&why)) throw Error(path + ": " + why);
  if (!m.isValid(&why)) throw Error(path + ": " + why);
  return r;
}

nlohmann::json RobotProfile::record() const {
  BakeOptions o;
  applyTo(&o);
  // The camera as a bake records it (one spelling of its fields).
  const nlohmann::json camera_record = nlohmann::json::parse(optionsRecord(o))["camera"];
  return {{"name", name},
          {"file", file},
          {"sha256", sha256},
          {"camera", camera_record},
          {"mount",
           {{"height_m", camera_height_m},
            {"pitch_down_deg", camera_pitch_down_deg},
            {"tilts_deg", tilts_deg},
            {"tilt_speed_radps", motion.tilt_radps}}},
          {"base",
           {{"radius_m", robot_radius_m},
            {"linear_speed_mps", motion.v_lin_mps},
            {"angular_speed_radps", motion.omega_radps}}},
          {"dwell_s", motion.t_dwell_s}};
}

void RobotProfile::applyTo(BakeOptions* o) const {
  o->camera = camera;
  o->camera_height_m = camera_height_m;
  o->camera_pitch_down_deg = camera_pitch_down_deg;
  o->tilts_deg = tilts_deg;
  o->robot_radius_m = robot_radius_m;
  o->robot = name;
  o->robot_sha256 = sha256;
}

void RobotProfile::applyTo(MapOptions* o) const { o->robot_radius_m = robot_radius_m; }

Semantics readSemantics(const std::string& path) {
  const YAML::Node root = loadYaml(path, "semantics file");
  if (!root.IsMap())
    throw Error(path + ": semantics must be a YAML mapping (see maps/semantics.yaml)");
  Semantics s;
  int version = 0;
  auto pair = [&](const YAML::Node& n, const std::string& what) {
    const auto v = n.as<std::vector<double>>();
    if (v.size() != 2) throw Error(where(path, n) + ": '" + what + "' must be [min, max]");
    return v;
  };
  readSection(
      path, root, "semantics",
      {{"vantage_semantics", to(&version)},
       {"clearance_m", to(&s.clearance_m)},
       {"max_object_height_m", to(&s.max_object_height_m)},
       {"containers",
        [&](const YAML::Node& n) {
          if (!n.IsMap())
            throw Error(where(path, n) + ": 'containers' must map class names to rules");
          for (const auto& kv : n) {
            ContainerClass c;
            if (!kv.first.IsScalar())
              throw Error(where(path, kv.first) + ": a container class name must be a name");
            c.name = kv.first.Scalar();
            // Both ranges are what makes a class: no defaults (a counter would become a table).
            for (const char* required : {"height_m", "area_m2"})
              if (!kv.second.IsMap() || !kv.second[required])
                throw Error(where(path, kv.second) + ": container class '" + printable(c.name) +
                            "' needs '" + required + ": [min, max]' (see maps/semantics.yaml)");
            readSection(path, kv.second, "containers." + c.name,
                        {{"height_m",
                          [&](const YAML::Node& v) {
                            const auto h = pair(v, "containers." + c.name + ".height_m");
                            c.min_height_m = h[0];
                            c.max_height_m = h[1];
                          }},
                         {"area_m2", [&](const YAML::Node& v) {
                            const auto a = pair(v, "containers." + c.name + ".area_m2");
                            c.min_area_m2 = a[0];
                            c.max_area_m2 = a[1];
                          }}});
            s.classes.push_back(c);
          }
        }},
       {"objects",
        [&](const YAML::Node& n) {
          if (!n.IsMap())
            throw Error(where(path, n) + ": 'objects' must map object names to container classes");
          for (const auto& kv : n)
            s.objects[kv.first.as<std::string>()] = kv.second.as<std::vector<std::string>>();
        }},
       {"hand_containers", [&](const YAML::Node& n) {
          if (!n.IsSequence()) throw Error(where(path, n) + ": 'hand_containers' must be a list");
          for (const auto& e : n) {
            HandContainer h;
            // A hand container is drawn by hand: each of its fields is the user's, no default.
            for (const char* required : {"name", "class", "height_m", "polygon"})
              if (!e.IsMap() || !e[required])
                throw Error(where(path, e) + ": a hand container needs '" + required +
                            "' (name, class, height_m and polygon; see maps/semantics.yaml)");
            readSection(path, e, "hand_containers[]",
                        {{"name", to(&h.name)},
                         {"class", to(&h.cls)},
                         {"height_m", to(&h.height_m)},
                         {"polygon", [&](const YAML::Node& v) {
                            for (const auto& q : v) {
                              const auto xy = q.as<std::vector<double>>();
                              if (xy.size() != 2)
                                throw Error(where(path, q) + ": polygon points are [x, y]");
                              h.polygon.push_back({xy[0], xy[1]});
                            }
                          }}});
            s.hand_containers.push_back(h);
          }
        }}});
  if (version != 1)
    throw Error(path + ": needs 'vantage_semantics: 1' (this vantage reads version 1)");
  std::string why;
  if (!s.isValid(&why)) throw Error(path + ": " + why);
  return s;
}

nlohmann::json toJson(const MapStats& s) {
  return {{"resolution_m", s.resolution_m},
          {"min_m", {s.min_m[0], s.min_m[1], s.min_m[2]}},
          {"max_m", {s.max_m[0], s.max_m[1], s.max_m[2]}},
          {"nodes", s.nodes},
          {"occupied_leaves", s.occupied_leaves},
          {"free_leaves", s.free_leaves},
          {"occupied_voxels", s.occupied_voxels},
          {"free_voxels", s.free_voxels},
          {"unknown_voxels", s.unknown_voxels},
          {"memory_bytes", s.memory_bytes}};
}

nlohmann::json toJson(const MapOptions& o) {
  return {{"resolution_m", o.resolution_m},
          {"scan_stride_m", o.scan_stride_m},
          {"sensor_heights_m", o.sensor_heights_m},
          {"angular_step_deg", o.angular_step_deg},
          {"max_range_m", o.max_range_m},
          {"robot_radius_m", o.robot_radius_m},
          {"floor_max_height_m", o.floor_max_height_m},
          {"body_min_height_m", o.body_min_height_m},
          {"margin_m", o.margin_m},
          {"insertion", o.insertion},
          {"seed", o.seed}};
}

ProgressFn progressPrinter(bool quiet) {
  if (quiet) return {};
  return [last_phase = std::string(), last_decile = -1](std::string_view phase, double f) mutable {
    const int decile = static_cast<int>(f * 10);
    if (phase == last_phase && decile == last_decile) return;
    if (phase != last_phase || decile != last_decile) {
      std::cerr << "[vantage] " << phase << " " << static_cast<int>(f * 100) << "%\n";
    }
    last_phase = std::string(phase);
    last_decile = decile;
  };
}

namespace {

/// The flag of each option field the library's messages may name (vantage/core/error.h).
struct FlagOf {
  const char* field;
  const char* flag;
  bool boolean;  ///< a switch ("set overwrite" → "pass --force")
};
constexpr FlagOf kFlags[] = {
    {"overwrite", "--force", true},
    {"device_memory_mb", "--device-memory-mb", false},
    {"viewpoint_stride_m", "--viewpoint-stride", false},
    {"backend", "--backend", false},
    {"model_path", "--model-path", false},
    {"strict", "--strict", true},
    {"bounds", "--bounds", false},
    {"resolution_m", "--resolution", false},
    {"expected_resolution_m", "bake.resolution_m (in --config)", false},
    {"height_tolerance_m", "--tolerance", false},
    {"min_points_per_cell", "--min-points", false},
};

/// Replaces `from` where it stands as a whole word.
void replaceAll(std::string* s, const std::string& from, const std::string& to) {
  auto word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  for (size_t at = s->find(from); at != std::string::npos;) {
    const size_t end = at + from.size();
    if ((at > 0 && word((*s)[at - 1])) ||
        (end < s->size() && word(from.back()) && word((*s)[end]))) {
      at = s->find(from, end);
      continue;
    }
    s->replace(at, from.size(), to);
    at = s->find(from, at + to.size());
  }
}

}  // namespace

std::string forCommandLine(const Error& e) {
  // One line, and nothing a file put into the message (an escape sequence, a bell, a stray
  // byte) reaches the terminal as it is.
  std::string m = printable(e.what(), 4000);
  for (const std::string& field : e.options())
    for (const auto& f : kFlags) {
      if (field != f.field) continue;
      if (f.boolean) {
        replaceAll(&m, "set " + field, std::string("pass ") + f.flag);
      } else {
        replaceAll(&m, "set " + field + " to ", std::string("use ") + f.flag + " ");
      }
      replaceAll(&m, field, f.flag);
    }
  return m;
}

}  // namespace vantage::cli
