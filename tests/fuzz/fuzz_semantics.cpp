// Fuzz target semantics: cli::readSemantics (tools/commands.h) on the input as a semantics.yaml.
#include "commands.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("semantics") / "semantics.yaml";
  fuzz::writeFile(path, data, size);
  fuzz::contract("readSemantics", [&] { (void)cli::readSemantics(path.string()); });
  return 0;
}
