// Fuzz target semantics: config::readSemantics (vantage/config/semantics.h) on the input as a
// semantics.yaml.
#include "fuzz_support.h"
#include "vantage/config/semantics.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("semantics") / "semantics.yaml";
  fuzz::writeFile(path, data, size);
  fuzz::contract("readSemantics", [&] { (void)config::readSemantics(path.string()); });
  return 0;
}
