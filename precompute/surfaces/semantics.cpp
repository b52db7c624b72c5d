// What semantics.yaml may say: the consistency of classes, objects and hand-given containers.
#include "vantage/precompute/semantics.h"

#include <cmath>
#include <set>
#include <sstream>

namespace vantage {

bool Semantics::isValid(std::string* error) const {
  std::ostringstream e;
  std::set<std::string> names;
  for (const auto& c : classes) {
    if (!names.insert(c.name).second) e << "container class '" << c.name << "' is defined twice; ";
    if (!(c.min_height_m < c.max_height_m) || !std::isfinite(c.min_height_m) ||
        !std::isfinite(c.max_height_m))
      e << "class '" << c.name << "': height range must have min < max; ";
    if (!(c.min_area_m2 >= 0 && c.min_area_m2 < c.max_area_m2))
      e << "class '" << c.name << "': area range must have 0 <= min < max; ";
  }
  for (const auto& [object, list] : objects) {
    if (list.empty()) e << "object '" << object << "' has no container classes; ";
    for (const auto& c : list)
      if (!names.count(c))
        e << "object '" << object << "' names unknown container class '" << c << "'; ";
  }
  for (const auto& [object, weights] : object_weights) {
    double sum = 0;
    for (const auto& [c, w] : weights) {
      if (!names.count(c))
        e << "object '" << object << "' weighs unknown container class '" << c << "'; ";
      if (!std::isfinite(w) || w < 0)
        e << "object '" << object << "': the weight of '" << c << "' must be a number >= 0; ";
      else
        sum += w;
    }
    if (!(sum > 0)) e << "object '" << object << "': its weights sum to no positive mass; ";
  }
  for (const auto& h : hand_containers) {
    if (!names.count(h.cls))
      e << "hand container '" << h.name << "' has unknown class '" << h.cls << "'; ";
    if (h.polygon.size() < 3) e << "hand container '" << h.name << "' needs >= 3 polygon points; ";
    if (h.polygon.size() > 10000)
      e << "hand container '" << h.name << "' has more than 10000 polygon points; ";
    bool finite = std::isfinite(h.height_m) && std::abs(h.height_m) < 1e4;
    for (const auto& p : h.polygon)
      finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::abs(p[0]) < 1e6 &&
               std::abs(p[1]) < 1e6;
    if (!finite)
      e << "hand container '" << h.name
        << "': its height and corners must be finite numbers (metres, within 1000 km); ";
  }
  if (classes.empty()) e << "no container classes defined; ";
  if (!(clearance_m > 0 && clearance_m <= 3)) e << "clearance_m must be in (0, 3] m; ";
  if (!(max_object_height_m >= 0 && max_object_height_m < clearance_m))
    e << "max_object_height_m must be in [0, clearance_m); ";
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  if (error) *error = s;
  return s.empty();
}

}  // namespace vantage
