#pragma once
/// @file config.h
/// The stages' options from the files people write, and their records: a config file's `map:`
/// and `bake:` sections, a robot profile (vantage/runtime/robot_profile.h) applied to the map's
/// and the bake's options, and the options and statistics as JSON for the records beside maps.
/// Each front end (the command line, Python) reads configs through these, then applies its own
/// flags or arguments on top.
#include <nlohmann/json.hpp>
#include <string>

#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/robot_profile.h"

namespace vantage::config {

/// Reads the `map:` section of a config YAML into `options` (strict: unknown keys, and sections
/// other than map: and bake:, are errors). @throws Error naming file, line and key.
void applyMapConfig(const std::string& path, MapOptions* options);
/// Reads the `bake:` section of a config YAML into `options`. @throws Error as applyMapConfig.
void applyBakeConfig(const std::string& path, BakeOptions* options);

/// The profile's camera, mount, radius and name (with its file's hash) into a bake's options.
void applyRobotProfile(const RobotProfile& profile, BakeOptions* options);
/// The profile's radius into the map builder's options.
void applyRobotProfile(const RobotProfile& profile, MapOptions* options);

/// The map builder's options (MAP.bt.json's `options`).
nlohmann::json toJson(const MapOptions& o);
/// A map's voxel statistics (MAP.bt.json's `map` section, vantage info --json).
nlohmann::json toJson(const MapStats& s);
/// A robot profile's record (RobotProfile::record()) as JSON.
nlohmann::json toJson(const RobotProfile& r);

}  // namespace vantage::config
