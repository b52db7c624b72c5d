// Robot profiles (robot_profile.h): maps/robots/*.yaml read strictly, validated, recorded.
#include "vantage/runtime/robot_profile.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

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
  for (const char* key : {"mount", "base"})
    if (!root[key]) throw Error(path + ": the profile has no '" + key + ":' section");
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
