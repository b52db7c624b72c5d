// ModelStore::isStore (recognize.h): whether a folder holds a model store's manifest. Needs no
// PCL, so every build (and the command line before it loads its PCL plugin) can tell a store from
// a bake bundle (`vantage info`) and knows which folders `train --force` may replace.
#include <fstream>
#include <nlohmann/json.hpp>

#include "vantage/perception/recognize.h"

namespace vantage {

bool ModelStore::isStore(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path m = dir / "manifest.json";
  if (!std::filesystem::is_regular_file(m, ec) || std::filesystem::file_size(m, ec) > (16u << 20))
    return false;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(m), nullptr, false);
  return j.is_object() && j.contains("vantage_model_store");
}

}  // namespace vantage
