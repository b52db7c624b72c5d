#include "vantage/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <system_error>

#include "vantage/error.h"

namespace vantage {

namespace fs = std::filesystem;

fs::path temporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return tmp;
}

void writeAtomically(const fs::path& target, const std::function<void(const fs::path&)>& write,
                     bool overwrite) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw Error(target.string() + ": output folder '" + folder.string() +
                "' does not exist; create it first");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(target.string() + ": output folder '" + folder.string() + "' is not writable");
  if (!overwrite && fs::exists(target, ec))
    throw Error(target.string() + ": already exists; pass --force to overwrite it");
  const fs::path tmp = temporarySibling(target);
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw Error(target.string() + ": could not be written: " + e.code().message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace vantage
