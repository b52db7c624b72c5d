// Explored masks as .npy files with their records (explored_mask.h).
#include "vantage/config/explored_mask.h"

#include <algorithm>
#include <fstream>
#include <numeric>

#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/npy.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/session.h"

namespace vantage::config {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMaskKey = "vantage_explored_mask";
constexpr const char* kBundleKey = "bundle_manifest_sha256";

/// The record beside `path` when it is one vantage wrote; null otherwise.
nlohmann::json maskRecord(const std::string& path) {
  const fs::path record = maskRecordPath(path);
  std::error_code ec;
  if (!fs::is_regular_file(record, ec)) return nullptr;
  try {
    nlohmann::json j = nlohmann::json::parse(readSmallFile(record, 1 << 16, "mask record"));
    if (j.is_object() && j.contains(kMaskKey) && j.contains(kBundleKey) &&
        j[kBundleKey].is_string())
      return j;
  } catch (const std::exception&) {  // not ours: unreadable, or not JSON
  }
  return nullptr;
}

}  // namespace

fs::path maskRecordPath(const std::string& path) { return fs::path(path + ".json"); }

std::vector<uint8_t> readExploredMask(const std::string& path, const Bundle& b) {
  const NpyArray a = readNpy(path);
  if (a.dtype != "|u1" || a.count() != b.cells())
    throw Error(path + ": explored mask must be a uint8 .npy of " + std::to_string(b.cells()) +
                " cells (this bundle's), got " + a.dtype + " with " + std::to_string(a.count()));
  const nlohmann::json record = maskRecord(path);
  if (!record.is_null() && record[kBundleKey].get<std::string>() != bundleIdentity(b))
    throw Error(path + ": is the explored mask of another bundle (its record " +
                maskRecordPath(path).filename().string() + " names " +
                printable(record.value("bundle", std::string("another")), 120) + "), not of " +
                b.dir.string() + "; give this bundle's mask, or none to start unexplored");
  const uint8_t* v = a.as<uint8_t>();
  std::vector<uint8_t> mask(v, v + a.count());
  for (const uint8_t x : mask)
    if (x > 1)
      throw Error(path + ": explored mask holds a value " + std::to_string(x) +
                  " (a mask holds 0 and 1 only)");
  return mask;
}

void checkMaskOutput(const std::string& path, const Bundle& b, bool overwrite,
                     const std::string& input) {
  if (path.empty()) return;
  checkFileOutput(path, true, file_kind::kAny);  // the folder is there and writable; no folder
  std::error_code ec;
  const fs::path record = maskRecordPath(path);
  if (!fs::exists(path, ec) && !fs::exists(record, ec)) return;
  const nlohmann::json r = maskRecord(path);
  if (fs::exists(record, ec) && r.is_null())
    throw Error(record.string() +
                ": exists and is not a mask record vantage wrote, so it is not replaced, even "
                "with --force; choose another --write-explored path or remove it yourself");
  // The mask this command reads, updated in place: the command reads it as --explored with
  // readExploredMask, which refuses it unless it is a mask of this bundle.
  if (!input.empty() && fs::equivalent(path, input, ec)) return;
  if (r.is_null())
    throw Error(path + ": exists and is not an explored mask vantage wrote (no record " +
                record.filename().string() +
                " beside it names one), so it is not replaced, even with --force; choose "
                "another --write-explored path or remove the file yourself");
  if (!overwrite)
    throw Error(path +
                    ": an explored mask exists there; set overwrite to replace it (or give it "
                    "as --explored too, to update it in place)",
                {"overwrite"});
}

void stageExploredMask(AtomicOutputs* outs, const std::string& path, const Bundle& b,
                       const std::vector<uint8_t>& mask, nlohmann::json provenance) {
  outs->file(path, [&](const fs::path& tmp) {
    writeNpy(tmp, {b.cells()}, mask);
    const NpyArray back = readNpy(tmp);  // the writer never leaves what the reader refuses
    if (back.dtype != "|u1" || back.count() != b.cells() ||
        !std::equal(mask.begin(), mask.end(), back.as<uint8_t>()))
      throw Error(path + ": the mask written does not read back; nothing was written");
  });
  nlohmann::json j = std::move(provenance);
  j[kMaskKey] = 1;
  j["bundle"] = fs::absolute(b.dir).lexically_normal().string();
  j[kBundleKey] = bundleIdentity(b);
  j["cells"] = b.cells();
  j["explored"] = std::accumulate(mask.begin(), mask.end(), int64_t{0});
  outs->file(maskRecordPath(path), [&](const fs::path& tmp) {
    std::ofstream f(tmp);
    f << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    finishWrite(f, tmp);
    // The record's reader takes what was written (it is what lets the mask be replaced later).
    const auto back =
        nlohmann::json::parse(readSmallFile(tmp, 1 << 16, "mask record"), nullptr, false);
    if (!back.is_object() || back.value(kBundleKey, std::string()) != j[kBundleKey])
      throw Error(maskRecordPath(path).string() + ": the record written does not read back");
  });
}

}  // namespace vantage::config
