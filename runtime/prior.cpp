// Object-location priors over container cells (prior.h).
#include "vantage/runtime/prior.h"

#include <cmath>
#include <cstring>
#include <numeric>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"

namespace vantage {

namespace fs = std::filesystem;

std::string checkPrior(const Bundle& b, const std::vector<double>& mass) {
  if (static_cast<int64_t>(mass.size()) != b.cells())
    return "has " + std::to_string(mass.size()) + " weights, the bundle " + b.dir.string() + " " +
           std::to_string(b.cells()) + " container cells (one weight per cell; was it made for " +
           "another bundle?)";
  double sum = 0;
  for (size_t c = 0; c < mass.size(); ++c) {
    if (!std::isfinite(mass[c]) || mass[c] < 0)
      return "weight " + std::to_string(c) + " is negative or not finite";
    sum += mass[c];
  }
  if (!(sum > 0) || !std::isfinite(sum)) return "sums to no positive mass";
  return "";
}

namespace {
void normalise(std::vector<double>* mass) {
  const double sum = std::accumulate(mass->begin(), mass->end(), 0.0);
  for (double& m : *mass) m /= sum;
}
}  // namespace

Prior uniformPrior(const Bundle& b) {
  if (b.cells() == 0) throw Error(b.dir.string() + ": the bundle has no container cell");
  Prior p;
  p.mass.assign(static_cast<size_t>(b.cells()), 1.0 / static_cast<double>(b.cells()));
  return p;
}

Prior objectPrior(const Bundle& b, const std::string& object,
                  const std::map<std::string, double>& class_weights) {
  const std::string who = "prior for object '" + object + "'";
  for (const auto& [cls, w] : class_weights)
    if (!std::isfinite(w) || w < 0)
      throw Error(who + ": the weight of class '" + cls + "' is negative or not finite");
  // Cells per class, then each class's weight over its cells.
  std::map<std::string, int64_t> cells_of;
  for (int64_t c = 0; c < b.cells(); ++c) {
    const int32_t id = b.containerOf(c);
    if (id >= 1 && static_cast<size_t>(id) <= b.container_class.size())
      ++cells_of[b.container_class[static_cast<size_t>(id - 1)]];
  }
  Prior p;
  p.mass.assign(static_cast<size_t>(b.cells()), 0.0);
  nlohmann::json used = nlohmann::json::object();
  for (int64_t c = 0; c < b.cells(); ++c) {
    const int32_t id = b.containerOf(c);
    if (id < 1 || static_cast<size_t>(id) > b.container_class.size()) continue;
    const std::string& cls = b.container_class[static_cast<size_t>(id - 1)];
    const auto w = class_weights.find(cls);
    if (w == class_weights.end() || w->second <= 0) continue;
    p.mass[static_cast<size_t>(c)] = w->second / static_cast<double>(cells_of[cls]);
    used[cls] = w->second;
  }
  if (used.empty()) {
    std::string names;
    for (const auto& [cls, w] : class_weights) names += (names.empty() ? "" : ", ") + cls;
    throw Error(who + ": " + b.dir.string() + " has no container of a class it is found on (" +
                names + "); give a prior file instead");
  }
  normalise(&p.mass);
  p.source = {{"kind", "object"}, {"object", object}, {"weights", used}};
  return p;
}

Prior readPrior(const Bundle& b, const fs::path& npy) {
  const NpyArray a = readNpy(npy);
  const std::string who = "prior " + npy.string();
  if (a.shape.size() != 1 || (a.dtype != "<f4" && a.dtype != "<f8"))
    throw Error(who + ": expected a 1-D float32 or float64 array (one weight per container cell)",
                {"prior"});
  Prior p;
  p.mass.resize(static_cast<size_t>(a.count()));
  for (size_t c = 0; c < p.mass.size(); ++c) {
    if (a.dtype == "<f4") {
      float f;
      std::memcpy(&f, a.data.data() + 4 * c, 4);
      p.mass[c] = f;
    } else {
      std::memcpy(&p.mass[c], a.data.data() + 8 * c, 8);
    }
  }
  const std::string why = checkPrior(b, p.mass);
  if (!why.empty()) throw Error(who + ": " + why, {"prior"});
  normalise(&p.mass);
  p.source = {{"kind", "file"}, {"path", npy.string()}, {"sha256", sha256File(npy)}};
  return p;
}

Prior bundlePrior(const Bundle& b) {
  const auto o = nlohmann::json::parse(b.manifest.options_json, nullptr, false);
  if (!b.manifest.object.empty() && o.is_object() && o.contains("prior_weights") &&
      o["prior_weights"].is_object() && !o["prior_weights"].empty()) {
    std::map<std::string, double> w;
    for (const auto& [cls, v] : o["prior_weights"].items())
      if (v.is_number()) w[cls] = v.get<double>();
    return objectPrior(b, b.manifest.object, w);
  }
  return uniformPrior(b);
}

}  // namespace vantage
