// Strict YAML sections (yaml_section.h).
#include "vantage/core/yaml_section.h"

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"

namespace vantage::yaml {

YAML::Node loadFile(const std::string& path, const char* what) {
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

}  // namespace vantage::yaml
