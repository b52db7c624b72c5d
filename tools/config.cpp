#include <yaml-cpp/yaml.h>

#include <iostream>
#include <set>

#include "commands.h"
#include "vantage/error.h"

namespace vantage::cli {

namespace {
std::vector<std::string> g_command_line;
}

const std::vector<std::string>& commandLine() { return g_command_line; }
void setCommandLine(int argc, char** argv) { g_command_line.assign(argv, argv + argc); }

void applyMapConfig(const std::string& path, MapOptions* o) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": config file does not exist or cannot be read");
  } catch (const YAML::Exception& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw Error(path + ": a config must be a YAML mapping of sections (map: ...)");
  const YAML::Node m = root["map"];
  if (!m) return;
  if (!m.IsMap()) throw Error(path + ": 'map' must be a mapping of options");
  auto where = [&](const YAML::Node& n) { return path + ":" + std::to_string(n.Mark().line + 1); };
  for (const auto& kv : m) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "resolution_m") o->resolution_m = v.as<double>();
      else if (key == "scan_stride_m") o->scan_stride_m = v.as<double>();
      else if (key == "sensor_heights_m") o->sensor_heights_m = v.as<std::vector<double>>();
      else if (key == "angular_step_deg") o->angular_step_deg = v.as<double>();
      else if (key == "max_range_m") o->max_range_m = v.as<double>();
      else if (key == "robot_radius_m") o->robot_radius_m = v.as<double>();
      else if (key == "floor_max_height_m") o->floor_max_height_m = v.as<double>();
      else if (key == "body_min_height_m") o->body_min_height_m = v.as<double>();
      else if (key == "margin_m") o->margin_m = v.as<double>();
      else if (key == "insertion") o->insertion = v.as<std::string>();
      else if (key == "seed") o->seed = v.as<uint64_t>();
      else
        throw Error(where(kv.first) + ": unknown key 'map." + key +
                    "' (see 'vantage map --help' for the options)");
    } catch (const YAML::BadConversion&) {
      throw Error(where(v) + ": 'map." + key + "' has the wrong type ('" +
                  (v.IsScalar() ? v.Scalar() : std::string("a list or mapping")) + "')");
    }
  }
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
  return [last_phase = std::string(), last_decile = -1](std::string_view phase,
                                                        double f) mutable {
    const int decile = static_cast<int>(f * 10);
    if (phase == last_phase && decile == last_decile) return;
    if (phase != last_phase || decile != last_decile) {
      std::cerr << "[vantage] " << phase << " " << static_cast<int>(f * 100) << "%\n";
    }
    last_phase = std::string(phase);
    last_decile = decile;
  };
}

}  // namespace vantage::cli
