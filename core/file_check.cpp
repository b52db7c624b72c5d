#include "vantage/core/file_check.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/memory.h"

namespace vantage {

uint64_t regularFileSize(const std::filesystem::path& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw Error(path.string() + ": " + what + " does not exist (or cannot be read)");
  if (S_ISDIR(st.st_mode)) throw Error(path.string() + ": " + what + " is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    throw Error(path.string() + ": " + what +
                " is not a regular file (a FIFO, socket or device); give a file");
  return static_cast<uint64_t>(st.st_size);
}

std::string readSmallFile(const std::filesystem::path& path, uint64_t max_bytes,
                          const std::string& what) {
  const uint64_t size = regularFileSize(path, what);
  if (size > max_bytes)
    throw Error(path.string() + ": " + what + " is " + bytesText(static_cast<double>(size)) +
                ", more than the " + bytesText(static_cast<double>(max_bytes)) +
                " such a file can be; is it the right file?");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": " + what + " cannot be read");
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size)
    throw Error(path.string() + ": " + what + " cannot be read (it changed while being read)");
  return text;
}

void finishWrite(std::ofstream& out, const std::filesystem::path& path) {
  out.close();
  if (out.fail()) throw Error(path.string() + ": could not be written (disk full or read-only?)");
}

}  // namespace vantage
