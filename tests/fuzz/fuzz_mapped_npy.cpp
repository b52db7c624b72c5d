// Fuzz target mapped_npy: MappedNpy (vantage/core/npy.h) on the input as an .npy file. Beyond the
// contract: a mapped array has no negative dimension, lies inside the file, and every byte of
// it can be read (touched here: a mapping that ends early faults).
#include <cstdlib>

#include "fuzz_support.h"
#include "vantage/core/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("mapped_npy") / "input.npy";
  fuzz::writeFile(path, data, size);
  MappedNpy a;
  if (!fuzz::contract("MappedNpy", [&] { a = MappedNpy(path); })) return 0;
  for (const int64_t d : a.shape())
    if (d < 0) fuzz::fail("MappedNpy accepted a negative dimension (" + std::to_string(d) + ")");
  const long item = a.dtype().size() >= 3 ? std::strtol(a.dtype().c_str() + 2, nullptr, 10) : 0;
  if (item <= 0 || a.count() <= 0) return 0;
  const auto* begin = a.as<uint8_t>();
  // Overflow-safe: count × item must fit in the file after the header.
  const auto count = static_cast<unsigned __int128>(a.count());
  if (count * static_cast<unsigned>(item) > size)
    fuzz::fail("MappedNpy maps " + std::to_string(a.count()) + " items of " + a.dtype() +
               " from a file of " + std::to_string(size) + " bytes");
  const size_t bytes = static_cast<size_t>(a.count()) * static_cast<size_t>(item);
  unsigned sum = 0;
  for (size_t i = 0; i < bytes; ++i) sum += begin[i];
  volatile unsigned sink = sum;
  (void)sink;
  return 0;
}
