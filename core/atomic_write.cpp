#include "vantage/core/atomic_write.h"

#include <unistd.h>

#include <atomic>
#include <system_error>

#include "vantage/core/error.h"

namespace vantage {

namespace fs = std::filesystem;

fs::path temporarySibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return tmp;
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

AtomicOutputs::~AtomicOutputs() {
  std::error_code ec;
  for (const auto& s : staged_) fs::remove_all(s.tmp, ec);
}

void AtomicOutputs::stage(const fs::path& target, bool folder, const WriteFn& write) {
  const fs::path tmp = temporarySibling(target);
  std::error_code ec;
  try {
    if (folder && !fs::create_directory(tmp, ec))
      throw Error(target.string() + ": cannot create a folder beside it (" +
                  (ec ? ec.message() : std::string("exists")) + "); is its folder writable?");
    write(tmp);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw Error(target.string() + ": could not be written: " + e.code().message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  staged_.push_back({target, tmp, folder});
}

void AtomicOutputs::file(const fs::path& target, const WriteFn& write) {
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw Error(target.string() + ": is a folder; choose a file name for this output");
  checkOutput(target, overwrite_);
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
      // rename() cannot replace a non-empty folder: move the old one aside, then remove it.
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

void writeAtomically(const fs::path& target, const WriteFn& write, bool overwrite) {
  AtomicOutputs out(overwrite);
  out.file(target, write);
  out.commit();
}

}  // namespace vantage
