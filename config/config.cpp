// The configs and records of the stages (config.h): a config file's map: and bake: sections, a
// robot profile applied to the options, and the options and statistics as JSON.
#include "vantage/config/config.h"

#include "vantage/core/error.h"
#include "vantage/core/yaml_section.h"

namespace vantage::config {

using yaml::to;

void applyMapConfig(const std::string& path, MapOptions* o) {
  const YAML::Node root = yaml::loadFile(path, "config file");
  if (!root.IsMap())
    throw Error(path + ": a config must be a YAML mapping of sections (map: ..., bake: ...)");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key != "map" && key != "bake")
      throw Error(yaml::where(path, kv.first) + ": unknown config section '" + key +
                  "' (use map: and bake:)");
  }
  if (!root["map"]) return;
  yaml::readSection(path, root["map"], "map",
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
  const YAML::Node root = yaml::loadFile(path, "config file");
  if (!root.IsMap())
    throw Error(path + ": a config must be a YAML mapping of sections (map: ..., bake: ...)");
  if (!root["bake"]) return;
  auto& c = o->camera;
  yaml::readSection(
      path, root["bake"], "bake",
      {{"resolution_m", to(&o->expected_resolution_m)},
       {"camera",
        [&](const YAML::Node& n) {
          yaml::readSection(path, n, "bake.camera", yaml::cameraSetters(&c));
        }},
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

void applyRobotProfile(const RobotProfile& r, BakeOptions* o) {
  o->camera = r.camera;
  o->camera_height_m = r.camera_height_m;
  o->camera_pitch_down_deg = r.camera_pitch_down_deg;
  o->tilts_deg = r.tilts_deg;
  o->robot_radius_m = r.robot_radius_m;
  o->robot = r.name;
  o->robot_sha256 = r.sha256;
}

void applyRobotProfile(const RobotProfile& r, MapOptions* o) {
  o->robot_radius_m = r.robot_radius_m;
}

nlohmann::json toJson(const RobotProfile& r) { return nlohmann::json::parse(r.record()); }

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

}  // namespace vantage::config
