// The object catalogue with its default places (catalog.h).
#include "vantage/config/catalog.h"

#include <cstdlib>
#include <filesystem>

namespace vantage::config {

namespace fs = std::filesystem;

ObjectCatalog loadCatalog(const std::string& catalog, const std::string& objects_dir) {
  fs::path dir = objects_dir;
  if (dir.empty()) {
    const char* env = std::getenv("VANTAGE_OBJECTS_DIR");
    dir = env ? fs::path(env) : fs::path(VANTAGE_SOURCE_DIR) / ".." / "shared" / "data" / "objects";
  }
  return loadObjectCatalog(
      catalog.empty() ? fs::path(VANTAGE_SOURCE_DIR) / "maps" / "objects.yaml" : fs::path(catalog),
      dir);
}

}  // namespace vantage::config
