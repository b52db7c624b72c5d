// Fuzz target explored_mask: config::readExploredMask and config::checkMaskOutput
// (vantage/config/explored_mask.h) for the seed bundle (tests/fuzz/seed_bundle), on a mask
// file and the record beside it. Input: bytes 0-1, little-endian, the record's length L; then L
// bytes of MASK.npy.json (none when L is 0: a mask numpy wrote, with no record), then the mask's
// .npy. Beyond the contract: a mask read has one value per cell of the bundle, each 0 or 1.
// VANTAGE_FUZZ_WRITE_SEEDS=DIR writes corpus/explored_mask's seeds.
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "vantage/config/explored_mask.h"
#include "vantage/core/npy.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/session.h"

#ifndef VANTAGE_FUZZ_SEED_BUNDLE
#error "VANTAGE_FUZZ_SEED_BUNDLE (the base bundle folder) must be defined"
#endif

namespace {

namespace fs = std::filesystem;

/// The seed bundle, loaded once (masks name the bundle by its manifest).
const vantage::Bundle& seedBundle() {
  static const vantage::Bundle b = [] {
    try {
      vantage::BundleLoadOptions o;
      o.verify_hashes = false;  // seed_bundle holds the files Bundle::load reads, not all
      return vantage::Bundle::load(VANTAGE_FUZZ_SEED_BUNDLE, o);
    } catch (const std::exception& e) {
      vantage::fuzz::fail(std::string("the seed bundle does not load: ") + e.what());
    }
  }();
  return b;
}

std::string seed(const std::string& record, const std::string& npy) {
  const auto n = static_cast<uint16_t>(record.size());
  return std::string{static_cast<char>(n & 0xff), static_cast<char>(n >> 8)} + record + npy;
}

/// The seeds: a mask with its record, one without a record, one naming another bundle.
void writeSeeds(const fs::path& out, const fs::path& scratch) {
  using namespace vantage;
  const Bundle& b = seedBundle();
  std::vector<uint8_t> mask(static_cast<size_t>(b.cells()), 0);
  for (size_t i = 0; i < mask.size(); i += 3) mask[i] = 1;
  writeNpy(scratch / "seed.npy", {b.cells()}, mask);
  const std::string npy = fuzz::readFile(scratch / "seed.npy");
  nlohmann::json r = {{"vantage_explored_mask", 1}, {"vantage_version", "fuzz"},
                      {"bundle", "seed_bundle"},    {"bundle_manifest_sha256", bundleIdentity(b)},
                      {"cells", b.cells()},         {"explored", (mask.size() + 2) / 3}};
  fuzz::writeFile(out / "mask_with_record", seed(r.dump(), npy));
  fuzz::writeFile(out / "mask_numpy_wrote", seed("", npy));
  r["bundle_manifest_sha256"] = std::string(64, 'a');
  fuzz::writeFile(out / "mask_of_another_bundle", seed(r.dump(), npy));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const fs::path dir = fuzz::subDir("explored_mask", "masks");
  static const bool seeded = [] {
    if (const char* out = std::getenv("VANTAGE_FUZZ_WRITE_SEEDS")) writeSeeds(out, dir);
    return true;
  }();
  (void)seeded;
  if (size < 2) return 0;
  const size_t record = std::min<size_t>(size - 2, data[0] | (size_t{data[1]} << 8));
  std::error_code ec;
  fs::remove(dir / "mask.npy.json", ec);
  if (record > 0) fuzz::writeFile(dir / "mask.npy.json", data + 2, record);
  fuzz::writeFile(dir / "mask.npy", data + 2 + record, size - 2 - record);
  const Bundle& b = seedBundle();
  const std::string path = (dir / "mask.npy").string();
  std::vector<uint8_t> mask;
  if (fuzz::contract("readExploredMask", [&] { mask = config::readExploredMask(path, b); })) {
    if (static_cast<int64_t>(mask.size()) != b.cells())
      fuzz::fail("readExploredMask: " + std::to_string(mask.size()) + " values for " +
                 std::to_string(b.cells()) + " cells");
    for (const uint8_t v : mask)
      if (v > 1) fuzz::fail("readExploredMask: a value " + std::to_string(v) + " read");
  }
  fuzz::contract("checkMaskOutput", [&] { config::checkMaskOutput(path, b, true); });
  fuzz::contract("checkMaskOutput(in place)",
                 [&] { config::checkMaskOutput(path, b, false, path); });
  return 0;
}
