// Explored masks as .npy files (explored_mask.h).
#include "vantage/config/explored_mask.h"

#include <filesystem>

#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/npy.h"

namespace vantage::config {

std::vector<uint8_t> readExploredMask(const std::string& path, int64_t cells) {
  const NpyArray a = readNpy(path);
  if (a.dtype != "|u1" || a.count() != cells)
    throw Error(path + ": explored mask must be a uint8 .npy of " + std::to_string(cells) +
                " cells (this bundle's), got " + a.dtype + " with " + std::to_string(a.count()));
  return std::vector<uint8_t>(a.data.begin(), a.data.end());
}

void checkMaskOutput(const std::string& path, int64_t cells, bool overwrite) {
  if (path.empty()) return;
  std::error_code ec;
  bool ours = false;
  if (std::filesystem::is_regular_file(path, ec)) try {
      readExploredMask(path, cells);
      ours = true;
    } catch (const Error&) {
    }
  checkFileOutput(path, overwrite || ours, file_kind::kNpy);
}

}  // namespace vantage::config
