// semantics.yaml (semantics.h): object classes, container classes and hand-drawn containers,
// read strictly and validated.
#include "vantage/config/semantics.h"

#include "vantage/core/error.h"
#include "vantage/core/yaml_section.h"

namespace vantage::config {

namespace {

using yaml::to;
using yaml::where;

/// A [min, max] pair.
std::vector<double> range(const std::string& path, const YAML::Node& n, const std::string& what) {
  const auto v = n.as<std::vector<double>>();
  if (v.size() != 2) throw Error(where(path, n) + ": '" + what + "' must be [min, max]");
  return v;
}

/// One entry of `containers:`: a class name and its height and area ranges.
ContainerClass readContainerClass(const std::string& path, const YAML::Node& key,
                                  const YAML::Node& rules) {
  ContainerClass c;
  if (!key.IsScalar()) throw Error(where(path, key) + ": a container class name must be a name");
  c.name = key.Scalar();
  // Both ranges are what makes a class: no defaults (a counter would become a table).
  for (const char* required : {"height_m", "area_m2"})
    if (!rules.IsMap() || !rules[required])
      throw Error(where(path, rules) + ": container class '" + printable(c.name) + "' needs '" +
                  required + ": [min, max]' (see maps/semantics.yaml)");
  yaml::readSection(path, rules, "containers." + c.name,
                    {{"height_m",
                      [&](const YAML::Node& v) {
                        const auto h = range(path, v, "containers." + c.name + ".height_m");
                        c.min_height_m = h[0];
                        c.max_height_m = h[1];
                      }},
                     {"area_m2", [&](const YAML::Node& v) {
                        const auto a = range(path, v, "containers." + c.name + ".area_m2");
                        c.min_area_m2 = a[0];
                        c.max_area_m2 = a[1];
                      }}});
  return c;
}

void readContainerClasses(const std::string& path, const YAML::Node& n, Semantics* s) {
  if (!n.IsMap()) throw Error(where(path, n) + ": 'containers' must map class names to rules");
  for (const auto& kv : n) s->classes.push_back(readContainerClass(path, kv.first, kv.second));
}

void readObjects(const std::string& path, const YAML::Node& n, Semantics* s) {
  if (!n.IsMap())
    throw Error(where(path, n) + ": 'objects' must map object names to container classes");
  for (const auto& kv : n) {
    const auto object = kv.first.as<std::string>();
    std::vector<std::string>& classes = s->objects[object];
    std::map<std::string, double>& weights = s->object_weights[object];
    if (kv.second.IsSequence()) {  // [table, counter]: each the same weight
      classes = kv.second.as<std::vector<std::string>>();
      for (const auto& c : classes) weights[c] = 1.0;
    } else if (kv.second.IsMap()) {  // {table: 0.6, counter: 0.3}: the weight of each
      for (const auto& w : kv.second) {
        const auto c = w.first.as<std::string>();
        if (!w.second.IsScalar())
          throw Error(where(path, w.second) + ": objects." + object + "." + c +
                      " must be a weight (a number >= 0)");
        double v = 0;
        try {
          v = w.second.as<double>();
        } catch (const YAML::Exception&) {
          throw Error(where(path, w.second) + ": objects." + object + "." + c +
                      " must be a weight (a number >= 0)");
        }
        classes.push_back(c);
        weights[c] = v;
      }
    } else {
      throw Error(where(path, kv.second) + ": objects." + object +
                  " must list container classes or map them to weights");
    }
  }
}

/// One entry of `hand_containers:`.
HandContainer readHandContainer(const std::string& path, const YAML::Node& e) {
  HandContainer h;
  // A hand container is drawn by hand: each of its fields is the user's, no default.
  for (const char* required : {"name", "class", "height_m", "polygon"})
    if (!e.IsMap() || !e[required])
      throw Error(where(path, e) + ": a hand container needs '" + required +
                  "' (name, class, height_m and polygon; see maps/semantics.yaml)");
  yaml::readSection(path, e, "hand_containers[]",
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
  return h;
}

void readHandContainers(const std::string& path, const YAML::Node& n, Semantics* s) {
  if (!n.IsSequence()) throw Error(where(path, n) + ": 'hand_containers' must be a list");
  for (const auto& e : n) s->hand_containers.push_back(readHandContainer(path, e));
}

}  // namespace

Semantics readSemantics(const std::string& path) {
  const YAML::Node root = yaml::loadFile(path, "semantics file");
  if (!root.IsMap())
    throw Error(path + ": semantics must be a YAML mapping (see maps/semantics.yaml)");
  Semantics s;
  int version = 0;
  yaml::readSection(
      path, root, "semantics",
      {{"vantage_semantics", to(&version)},
       {"clearance_m", to(&s.clearance_m)},
       {"max_object_height_m", to(&s.max_object_height_m)},
       {"containers", [&](const YAML::Node& n) { readContainerClasses(path, n, &s); }},
       {"objects", [&](const YAML::Node& n) { readObjects(path, n, &s); }},
       {"hand_containers", [&](const YAML::Node& n) { readHandContainers(path, n, &s); }}});
  if (version != 1)
    throw Error(path + ": needs 'vantage_semantics: 1' (this vantage reads version 1)");
  std::string why;
  if (!s.isValid(&why)) throw Error(path + ": " + why);
  return s;
}

}  // namespace vantage::config
