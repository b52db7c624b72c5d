#include "vantage/core/atomic_write.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>
#include <system_error>

#include "vantage/core/error.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {
constexpr const char* kTmpMark = ".tmp-";

/// The first `n` bytes of a regular file (fewer when it is shorter; none when it is not one).
std::string head(const fs::path& path, size_t n) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {};
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
  return s;
}

bool startsWith(const fs::path& path, std::string_view prefix) {
  return head(path, prefix.size()) == prefix;
}

bool isRecord(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > (64u << 20)) return false;
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("vantage_version");
}
/// "; the disk is full (12 KiB free) ..." when the folder of `target` has (almost) no space
/// left, taken before the failed output is removed; "" otherwise.
std::string fullDiskNote(const fs::path& target) {
  std::error_code ec;
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::space_info s = fs::space(folder, ec);
  if (ec || s.available >= (uintmax_t{1} << 20)) return "";
  fs::path shown = fs::absolute(folder, ec).lexically_normal();
  if (shown.filename().empty()) shown = shown.parent_path();  // "/data/." → "/data"
  return "; the disk holding " + shown.string() + " is full (" + std::to_string(s.available >> 10) +
         " KiB free): free some space or write elsewhere";
}
}  // namespace

namespace file_kind {
const FileKind kAny{};
const FileKind kOctoMap{"an OctoMap file",
                        [](const fs::path& p) { return startsWith(p, "# Octomap OcTree"); }};
const FileKind kRecord{"a record vantage wrote (JSON with vantage_version)", isRecord};
const FileKind kPng{"a PNG image",
                    [](const fs::path& p) { return startsWith(p, "\x89PNG\r\n\x1a\n"); }, ".png"};
const FileKind kPcd{"a PCD point cloud",
                    [](const fs::path& p) {
                      const std::string h = head(p, 64);
                      return h.rfind("# .PCD", 0) == 0 || h.rfind("VERSION", 0) == 0;
                    },
                    ".pcd"};
const FileKind kNpy{"an .npy array", [](const fs::path& p) { return startsWith(p, "\x93NUMPY"); }};
}  // namespace file_kind

fs::path temporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += kTmpMark + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return tmp;
}

int removeStaleTemporaries(const fs::path& target) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + kTmpMark;
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    // TARGET.tmp-PID-N, and only when process PID is gone: a run still writing keeps its own.
    const std::string rest = name.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size() ||
        rest.find_first_not_of("0123456789-") != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)
      continue;
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

void checkOutput(const fs::path& target, bool overwrite, const IsOursFn& is_ours) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw Error(target.string() + ": output folder '" + folder.string() +
                "' does not exist; create it first");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(target.string() + ": output folder '" + folder.string() + "' is not writable");
  if (!overwrite && fs::exists(target, ec))
    throw Error(target.string() + ": already exists; set overwrite to replace it", {"overwrite"});
  if (is_ours && fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec))
      throw Error(target.string() + ": exists and is not a folder; choose another output path");
    if (!is_ours(target))
      throw Error(target.string() +
                  ": exists and is not one of vantage's outputs, so it is not replaced; remove it "
                  "yourself or choose another output path");
  }
}

void checkFileOutput(const fs::path& target, bool overwrite, const FileKind& kind) {
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw Error(target.string() + ": is a folder; choose a file name for this output");
  if (kind.extension && target.extension() != kind.extension)
    throw Error(target.string() + ": " + kind.name + " is written here; name it with " +
                kind.extension);
  checkOutput(target, overwrite);
  if (kind.looks_like && fs::exists(target, ec) && !kind.looks_like(target))
    throw Error(target.string() + ": exists and is not " + kind.name +
                ", so it is not replaced, even when overwriting; remove it yourself or choose "
                "another output path");
}

AtomicOutputs::~AtomicOutputs() {
  std::error_code ec;
  for (const auto& s : staged_) fs::remove_all(s.tmp, ec);
}

void AtomicOutputs::stage(const fs::path& target, bool folder, const WriteFn& write) {
  removeStaleTemporaries(target);  // what killed runs left beside this very target
  const fs::path tmp = temporarySibling(target);
  std::error_code ec;
  try {
    if (folder && !fs::create_directory(tmp, ec))
      throw Error(target.string() + ": cannot create a folder beside it (" +
                  (ec ? ec.message() : std::string("exists")) + "); is its folder writable?");
    write(tmp);
  } catch (const fs::filesystem_error& e) {
    const std::string full = fullDiskNote(target);
    fs::remove_all(tmp, ec);
    throw Error(target.string() + ": could not be written: " + e.code().message() + full);
  } catch (const Error& e) {
    // A writer names the file it was writing, the temporary one; the user asked for the target.
    const std::string full = fullDiskNote(target);
    fs::remove_all(tmp, ec);
    std::string what = e.what();
    const std::string from = tmp.string(), to = target.string();
    for (size_t at = what.find(from); at != std::string::npos; at = what.find(from, at + to.size()))
      what.replace(at, from.size(), to);
    throw Error(what + full, e.options());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  staged_.push_back({target, tmp, folder});
}

void AtomicOutputs::file(const fs::path& target, const WriteFn& write, const FileKind& kind) {
  checkFileOutput(target, overwrite_, kind);
  stage(target, false, write);
}

void AtomicOutputs::folder(const fs::path& target, const WriteFn& write, const IsOursFn& is_ours) {
  // Without a way to recognise ours, no existing folder is replaced.
  checkOutput(
      target, overwrite_, is_ours ? is_ours : [](const fs::path&) { return false; });
  stage(target, true, write);
}

void AtomicOutputs::commit() {
  std::error_code ec;
  for (auto it = staged_.begin(); it != staged_.end(); it = staged_.erase(it)) {
    if (it->folder && fs::exists(it->target, ec)) {
      // rename() cannot replace a non-empty folder. Exchange the two in one step (Linux
      // renameat2): at every instant the target holds the whole old or the whole new folder.
      if (::renameat2(AT_FDCWD, it->tmp.c_str(), AT_FDCWD, it->target.c_str(), RENAME_EXCHANGE) ==
          0) {
        fs::remove_all(it->tmp, ec);  // now the old folder
        continue;
      }
      // A file system without the exchange: move the old one aside, then remove it.
      const fs::path old = temporarySibling(it->target);
      fs::rename(it->target, old, ec);
      if (ec) throw Error(it->target.string() + ": could not be replaced: " + ec.message());
      fs::rename(it->tmp, it->target, ec);
      if (ec) {
        std::error_code restore;
        fs::rename(old, it->target, restore);  // the user keeps the old folder
        throw Error(it->target.string() + ": could not be replaced: " + ec.message());
      }
      fs::remove_all(old, ec);
      continue;
    }
    fs::rename(it->tmp, it->target, ec);
    if (ec) throw Error(it->target.string() + ": could not be written: " + ec.message());
  }
}

void writeAtomically(const fs::path& target, const WriteFn& write, bool overwrite,
                     const FileKind& kind) {
  AtomicOutputs out(overwrite);
  out.file(target, write, kind);
  out.commit();
}

}  // namespace vantage
