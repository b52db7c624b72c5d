// Fuzz target npy: readNpy (vantage/core/npy.h) on the input as an .npy file. Beyond the
// contract: an array it returns has no negative dimension and exactly count × item-size bytes.
#include <cstdlib>

#include "fuzz_support.h"
#include "vantage/core/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("npy") / "input.npy";
  fuzz::writeFile(path, data, size);
  NpyArray a;
  if (!fuzz::contract("readNpy", [&] { a = readNpy(path); })) return 0;
  for (const int64_t d : a.shape)
    if (d < 0) fuzz::fail("readNpy accepted a negative dimension (" + std::to_string(d) + ")");
  const long item = a.dtype.size() >= 3 ? std::strtol(a.dtype.c_str() + 2, nullptr, 10) : 0;
  if (a.count() >= 0 && item > 0 &&
      a.data.size() != static_cast<size_t>(a.count()) * static_cast<size_t>(item))
    fuzz::fail("readNpy returned " + std::to_string(a.data.size()) + " bytes for " +
               std::to_string(a.count()) + " items of " + a.dtype);
  return 0;
}
