#include "vantage/core/memory.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

namespace {
std::atomic<uint64_t> limit_bytes{0};
}  // namespace

void setMemoryLimitBytes(uint64_t bytes) { limit_bytes = bytes; }

uint64_t availableMemoryBytes() {
  uint64_t bytes = 0;
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  uint64_t value = 0;
  while (in >> key >> value >> unit)
    if (key == "MemAvailable:") {
      bytes = value * 1024;
      break;
    }
  if (bytes == 0) {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) bytes = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page);
  }
  if (const char* env = std::getenv("VANTAGE_MAX_MEMORY_MB")) {
    char* end = nullptr;
    const double mb = std::strtod(env, &end);
    if (end != env && std::isfinite(mb) && mb > 0) {
      const auto cap = static_cast<uint64_t>(mb * 1024 * 1024);
      if (bytes == 0 || cap < bytes) bytes = cap;
    }
  }
  const uint64_t limit = limit_bytes;
  if (limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;
  return bytes;
}

std::string bytesText(double bytes) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  if (!std::isfinite(bytes)) return "an unbounded amount";
  if (bytes >= 1024.0 * 1024 * 1024 * 1024)
    s << bytes / (1024.0 * 1024 * 1024 * 1024) << " TiB";
  else if (bytes >= 1024.0 * 1024 * 1024)
    s << bytes / (1024.0 * 1024 * 1024) << " GiB";
  else if (bytes >= 1024.0 * 1024)
    s << bytes / (1024.0 * 1024) << " MiB";
  else if (bytes >= 1024.0)
    s << bytes / 1024.0 << " KiB";
  else
    return std::to_string(static_cast<int64_t>(bytes)) + " bytes";
  return s.str();
}

void checkMemory(double bytes, const std::string& what, const std::string& fix,
                 std::vector<std::string> options) {
  const uint64_t available = availableMemoryBytes();
  if (available == 0) return;  // nothing known: let the allocation tell
  if (std::isfinite(bytes) && bytes <= static_cast<double>(available)) return;
  throw Error(what + " needs " + bytesText(bytes) + ", more than the " +
                  bytesText(static_cast<double>(available)) + " this machine has available; " + fix,
              std::move(options));
}

}  // namespace vantage
