#pragma once
/// @file yaml_section.h
/// Strict reading of vantage's own YAML files (configs, semantics, robot profiles): every key of
/// a section must be one the reader knows, and a wrong key, type or shape is an Error naming the
/// file, the line and the key. This header includes yaml-cpp: link yaml-cpp where it is used.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

#include "vantage/kernels/camera.h"

namespace vantage::yaml {

/// The YAML document of `path`, a regular file of at most 64 MiB (`what` names it in errors:
/// "config file", "robot profile"). @throws Error naming the file (and the line) when it cannot
/// be read or is not YAML.
YAML::Node loadFile(const std::string& path, const char* what);

/// "path:line" of a node, for messages.
std::string where(const std::string& path, const YAML::Node& n);

/// Sets one field from a node; throws YAML::Exception on a wrong type.
using Setter = std::function<void(const YAML::Node&)>;

/// Applies each key of the mapping `section` (named `prefix` in messages) through its setter.
/// @throws Error naming file, line and key for a section that is not a mapping, an unknown key
///         (listing the allowed ones) or a value of the wrong type.
void readSection(const std::string& path, const YAML::Node& section, const std::string& prefix,
                 const std::map<std::string, Setter>& setters);

/// A setter that reads the node as a T into `*field`.
template <typename T>
Setter to(T* field) {
  return [field](const YAML::Node& n) { *field = n.as<T>(); };
}

/// The pinhole camera's keys (width_px … max_range_m), shared by a bake config's `camera:` and a
/// robot profile's.
std::map<std::string, Setter> cameraSetters(kernels::PinholeCamera* c);

}  // namespace vantage::yaml
