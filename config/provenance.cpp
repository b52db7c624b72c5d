// The records beside maps and bundles (provenance.h).
#include "vantage/config/provenance.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "vantage/core/hash.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/bundle.h"

namespace vantage::config {

std::string otherWorldWarning(const Bundle& b, const std::string& world) {
  using nlohmann::json;
  // The bundle names its map; `vantage map` wrote the map's record beside it, with the world's
  // hash first among its inputs. Where either is gone, there is nothing to compare.
  // A relative path (bundles baked before maps were recorded absolute) is tried from here and
  // from the bundle's folder, and any map of that name beside the bundle; only the very map
  // baked counts (its hash).
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path recorded = b.manifest.provenance.map.path;
  std::vector<fs::path> candidates = {recorded};
  if (recorded.is_relative())
    candidates.insert(candidates.end(), {b.dir.parent_path() / recorded, b.dir / recorded});
  // A bundle moved with its map (to another machine, another folder): the map beside it.
  candidates.push_back(b.dir.parent_path() / recorded.filename());
  fs::path map;
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c, ec) && sha256File(c) == b.manifest.provenance.map.sha256) {
      map = c;
      break;
    }
  if (map.empty()) return "";
  const json r = json::parse(readMapRecord(map).json, nullptr, false);
  if (r.is_discarded() || !r.contains("inputs") || !r["inputs"].is_array() || r["inputs"].empty() ||
      !r["inputs"][0].is_object() || !r["inputs"][0].contains("sha256") ||
      !r["inputs"][0]["sha256"].is_string())
    return "";
  if (r["inputs"][0]["sha256"].get<std::string>() == sha256File(world)) return "";
  return b.dir.string() + " was baked from " + b.manifest.provenance.map.path +
         ", whose record says it was mapped from another world than " + world +
         "; frames of this world need not match the bundle's cells";
}

}  // namespace vantage::config
