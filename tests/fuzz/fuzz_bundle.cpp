// Fuzz target bundle: Bundle::load (vantage/runtime/bundle.h) and one planning step on a real
// small bundle with one of its files replaced by the input.
//
// The base bundle is $VANTAGE_FUZZ_BUNDLE, else tests/fuzz/seed_bundle (compiled in); it is
// copied once into the scratch folder. Input: byte 0 picks the file (byte 0 % kFiles, below) and
// the policy of the plan (byte 0 / kFiles % 4) and the robot's start (byte 0 / (4 kFiles): the
// first position of that eighth of the bundle's viewpoint positions); the rest is the file's
// new content. The bundle is loaded without its hashes (verify_hashes = false), so the arrays'
// own validation is what is fuzzed, then planNextView runs and the chosen view is observed.
#include <cstdlib>
#include <iterator>

#include "fuzz_support.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/plan.h"
#include "vantage/runtime/search.h"

#ifndef VANTAGE_FUZZ_SEED_BUNDLE
#error "VANTAGE_FUZZ_SEED_BUNDLE (the base bundle folder) must be defined"
#endif

namespace {

namespace fs = std::filesystem;
namespace f = vantage::bundle::files;

/// The files Bundle::load reads, in selector order (corpus file names start with the index).
const char* const kFiles[] = {f::kManifest, f::kViewpoints,    f::kTargets,
                              f::kVOffsets, f::kVRows,         f::kVtOffsets,
                              f::kVtRows,   f::kPotentialYaml, f::kPotentialPgm};
constexpr size_t kFileCount = std::size(kFiles);

struct Work {
  fs::path base, dir;
  size_t replaced = kFileCount;  ///< the file changed by the last input (restored first)
};

Work& work() {
  static Work w = [] {
    Work w;
    const char* env = std::getenv("VANTAGE_FUZZ_BUNDLE");
    const fs::path seed = env && *env ? fs::path(env) : fs::path(VANTAGE_FUZZ_SEED_BUNDLE);
    w.base = vantage::fuzz::subDir("bundle", "base");
    w.dir = vantage::fuzz::subDir("bundle", "bundle");
    // Every file of the base bundle (the reader checks more files than kFiles replaces).
    std::error_code ec;
    for (fs::directory_iterator it(seed, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path name = it->path().filename();
      vantage::fuzz::copyFile(it->path(), w.base / name);
      vantage::fuzz::copyFile(it->path(), w.dir / name);
    }
    if (ec)
      vantage::fuzz::fail("base bundle " + seed.string() + ": cannot be copied: " + ec.message() +
                          " (set VANTAGE_FUZZ_BUNDLE)");
    try {
      vantage::BundleLoadOptions o;
      o.verify_hashes = false;
      vantage::Bundle::load(w.dir, o);
    } catch (const std::exception& e) {
      vantage::fuzz::fail("the base bundle " + seed.string() + " does not load: " + e.what() +
                          " (tests/fuzz/README.md: regenerate seed_bundle)");
    }
    return w;
  }();
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  if (size < 1) return 0;
  Work& w = work();
  if (w.replaced < kFileCount)
    fuzz::copyFile(w.base / kFiles[w.replaced], w.dir / kFiles[w.replaced]);
  w.replaced = data[0] % kFileCount;
  const auto policy = static_cast<Policy>((data[0] / kFileCount) % 4);
  fuzz::writeFile(w.dir / kFiles[w.replaced], data + 1, size - 1);
  const size_t pick = data[0] / (kFileCount * 4);  // 0 to 7: which eighth of the positions

  BundleLoadOptions options;
  options.verify_hashes = false;
  fuzz::contract("Bundle::load + planNextView", [&] {
    const Bundle b = Bundle::load(w.dir, options);
    if (b.positions.empty()) return;
    const auto& p = b.positions[b.positions.size() * pick / 8];
    const Pose2 robot{p[0], p[1], 0.0};
    SearchState s(b);
    const Plan plan = planNextView(b, s, robot, policy);
    (void)planJson(plan);
    if (!plan.done()) s.observe(plan.decision.viewpoint);
  });
  return 0;
}
