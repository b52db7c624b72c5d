// Fuzz target bundle_manifest: bundle::readManifest (vantage/core/bundle_format.h) on the input as
// a bundle's manifest.json. Beyond the contract: a manifest it accepts, written again with
// bundle::toJson, reads back.
#include "fuzz_support.h"
#include "vantage/core/bundle_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const auto dir = fuzz::subDir("bundle_manifest", "bundle");
  static const auto again = fuzz::subDir("bundle_manifest", "again");
  fuzz::writeFile(dir / bundle::files::kManifest, data, size);
  bundle::Manifest m;
  if (!fuzz::contract("bundle::readManifest", [&] { m = bundle::readManifest(dir); })) return 0;
  std::string text;
  if (!fuzz::contract("bundle::toJson", [&] { text = bundle::toJson(m); }))
    fuzz::fail("bundle::toJson refused a manifest that readManifest accepted");
  fuzz::writeFile(again / bundle::files::kManifest, text);
  try {
    bundle::readManifest(again);
  } catch (const Error& e) {
    fuzz::fail(std::string("a manifest readManifest accepted does not read back: ") + e.what());
  }
  return 0;
}
