// Robot profiles (robot_profile.h): maps/robots/*.yaml read strictly, validated, recorded.
#include "vantage/runtime/robot_profile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/sensor_mount.h"
#include "vantage/core/yaml_section.h"
#include "vantage/runtime/bundle.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

const fs::path kBuiltinDir = fs::path(VANTAGE_SOURCE_DIR) / "maps" / "robots";

/// The profile file of `name_or_file`: a built-in profile's, or the file itself.
fs::path profileFile(const std::string& name_or_file) {
  std::error_code ec;
  const fs::path given(name_or_file);
  const bool is_name = name_or_file.find('/') == std::string::npos &&
                       given.extension() != ".yaml" && given.extension() != ".yml";
  if (!is_name) {
    if (!fs::is_regular_file(given, ec))
      throw Error(name_or_file + ": robot profile does not exist or is not a file");
    return given;
  }
  const fs::path file = kBuiltinDir / (name_or_file + ".yaml");
  if (!fs::is_regular_file(file, ec)) {
    std::string list;
    for (const auto& n : builtinRobots()) list += (list.empty() ? "" : ", ") + n;
    throw Error("robot_profile " + name_or_file + ": no such built-in robot profile (built in: " +
                    list + "); or give a profile file (see maps/robots/README.md)",
                {"robot_profile"});
  }
  return file;
}

/// The sections of a profile, read into `r`; returns the format version it names.
std::string readProfile(const std::string& path, const YAML::Node& root, RobotProfile* r) {
  using yaml::to;
  std::string version;
  auto& m = r->motion;
  yaml::readSection(path, root, "robot",
                    {{"vantage_robot", to(&version)},
                     {"name", to(&r->name)},
                     {"description", to(&r->description)},
                     {"camera",
                      [&](const YAML::Node& n) {
                        auto setters = yaml::cameraSetters(&r->camera);
                        setters["model"] = [](const YAML::Node&) {};  // a description, for people
                        yaml::readSection(path, n, "camera", setters);
                      }},
                     {"mount",
                      [&](const YAML::Node& n) {
                        yaml::readSection(path, n, "mount",
                                          {{"height_m", to(&r->camera_height_m)},
                                           {"pitch_down_deg", to(&r->camera_pitch_down_deg)},
                                           {"tilts_deg", to(&r->tilts_deg)},
                                           {"tilt_speed_radps", to(&m.tilt_radps)}});
                      }},
                     {"base",
                      [&](const YAML::Node& n) {
                        yaml::readSection(path, n, "base",
                                          {{"radius_m", to(&r->robot_radius_m)},
                                           {"linear_speed_mps", to(&m.v_lin_mps)},
                                           {"angular_speed_radps", to(&m.omega_radps)}});
                      }},
                     {"dwell_s", to(&m.t_dwell_s)}});
  return version;
}

/// Each value against its range, named by the profile's own key and line ("base.dwell_s" at
/// line 12), not by the option it sets. RobotProfile::isValid stays the backstop.
void checkProfileKeys(const std::string& path, const YAML::Node& root, const RobotProfile& r) {
  const auto& c = r.camera;
  const auto& m = r.motion;
  const auto check = [&](const char* section, const char* key, double value, bool ok,
                         const std::string& range) {
    if (ok) return;
    const YAML::Node n = section[0] ? root[section][key] : root[key];
    const std::string name = section[0] ? std::string(section) + "." + key : std::string(key);
    std::ostringstream v;
    v << value;
    throw Error((n ? yaml::where(path, n) : path) + ": " + name + " = " + v.str() + " " + range);
  };
  check("camera", "width_px", c.width_px, c.width_px > 0 && c.width_px <= 16384,
        "must be 1 to 16384 px");
  check("camera", "height_px", c.height_px, c.height_px > 0 && c.height_px <= 16384,
        "must be 1 to 16384 px");
  check("camera", "fx_px", c.fx_px, c.fx_px > 0 && c.fx_px < 1e6, "must be in (0, 1e6) px");
  check("camera", "fy_px", c.fy_px, c.fy_px > 0 && c.fy_px < 1e6, "must be in (0, 1e6) px");
  check("camera", "cx_px", c.cx_px, std::isfinite(c.cx_px), "must be finite");
  check("camera", "cy_px", c.cy_px, std::isfinite(c.cy_px), "must be finite");
  check("camera", "max_range_m", c.max_range_m, c.max_range_m > 0 && c.max_range_m < 1000,
        "must be in (0, 1000) m");
  check("camera", "min_range_m", c.min_range_m, c.min_range_m >= 0 && c.min_range_m < c.max_range_m,
        "must be >= 0 and below max_range_m");
  check("mount", "height_m", r.camera_height_m, r.camera_height_m > 0 && r.camera_height_m < 3,
        "must be in (0, 3) m");
  check("mount", "pitch_down_deg", r.camera_pitch_down_deg, std::abs(r.camera_pitch_down_deg) < 90,
        "must be in (-90, 90) deg");
  check("mount", "tilts_deg", static_cast<double>(r.tilts_deg.size()),
        !r.tilts_deg.empty() && r.tilts_deg.size() <= 8,
        "values: give 1 to 8 tilts (a bake's 8 yaws × tilts fit 64 orientations)");
  for (const double t : r.tilts_deg)
    check("mount", "tilts_deg", t, std::abs(r.camera_pitch_down_deg + t) < 90,
          "takes the pitch (pitch_down_deg + tilt) outside (-90, 90) deg");
  check("mount", "tilt_speed_radps", m.tilt_radps, m.tilt_radps > 0 && m.tilt_radps <= 100,
        "must be in (0, 100] rad/s");
  check("base", "radius_m", r.robot_radius_m, r.robot_radius_m >= 0 && r.robot_radius_m < 2,
        "must be in [0, 2) m");
  check("base", "linear_speed_mps", m.v_lin_mps, m.v_lin_mps > 0 && m.v_lin_mps <= 100,
        "must be in (0, 100] m/s");
  check("base", "angular_speed_radps", m.omega_radps, m.omega_radps > 0 && m.omega_radps <= 100,
        "must be in (0, 100] rad/s");
  check("", "dwell_s", m.t_dwell_s, m.t_dwell_s > 0 && m.t_dwell_s <= 3600,
        "must be in (0, 3600] s");
}

}  // namespace

std::vector<std::string> builtinRobots() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kBuiltinDir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

RobotProfile loadRobotProfile(const std::string& name_or_file) {
  const fs::path file = profileFile(name_or_file);
  const std::string path = file.string();
  const YAML::Node root = yaml::loadFile(path, "robot profile");
  if (!root.IsMap()) throw Error(path + ": a robot profile must be a YAML mapping");
  RobotProfile r;
  r.file = path;
  r.sha256 = sha256File(file);
  r.name = file.stem().string();
  const std::string version = readProfile(path, root, &r);
  if (version != "1")
    throw Error(path + ": 'vantage_robot: 1' must name the profile format (got '" + version + "')");
  for (const char* key : {"camera", "mount", "base"})
    if (!root[key])
      throw Error(path + ": the profile has no '" + key + ":' section" +
                  (std::string(key) == "camera"
                       ? " (a bake would use the default Kinect; copy one from maps/robots/)"
                       : ""));
  // The camera whole: a profile that leaves out fx_px would bake the Kinect's in silence.
  for (const char* key :
       {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "min_range_m", "max_range_m"})
    if (!root["camera"][key])
      throw Error(yaml::where(path, root["camera"]) + ": camera: has no '" + key +
                  "' (a profile gives its camera whole: width_px, height_px, fx_px, fy_px, cx_px, "
                  "cy_px, min_range_m, max_range_m)");
  checkProfileKeys(path, root, r);
  std::string why;
  if (!r.isValid(&why)) throw Error(path + ": " + why);
  return r;
}

bool RobotProfile::isValid(std::string* error) const {
  // In the order a bake checks its options (BakeOptions::isValid), the others at their defaults:
  // a bake's 8 yaws times the tilts stay within the 64 orientations a bundle holds.
  constexpr int kBakeYaws = 8;
  std::string e = cameraProblem(camera);
  if (e.empty() && tilts_deg.size() * kBakeYaws > 64)
    e = "yaws must be >= 1 (and yaws × tilts <= 64), got " + std::to_string(kBakeYaws);
  if (e.empty()) e = tiltsProblem(tilts_deg, camera_pitch_down_deg);
  if (e.empty()) e = mountProblem(robot_radius_m, camera_height_m, camera_pitch_down_deg);
  if (e.empty()) motion.isValid(&e);
  if (error) *error = e;
  return e.empty();
}

std::string RobotProfile::record() const {
  const auto& c = camera;
  const nlohmann::json j = {
      {"name", name},
      {"file", file},
      {"sha256", sha256},
      // The camera as a bake records it (one spelling of its fields: optionsRecord).
      {"camera", cameraJson(c)},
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
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string otherRobotWarning(const Bundle& b, const std::string& profile_name) {
  const std::string& baked = b.manifest.robot;
  if (baked == profile_name) return "";
  return b.dir.string() + " was baked " +
         (baked.empty() ? std::string("without a robot profile") : "for robot '" + baked + "'") +
         "; robot_profile " + profile_name +
         " sets only the speeds and dwell here (bake with it for its camera)";
}

}  // namespace vantage
