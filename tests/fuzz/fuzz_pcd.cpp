// Fuzz target pcd: readPcd (vantage/perception/pcd.h, PCL's reader) on the input as a .pcd file.
// Beyond the contract: a cloud it returns has width × height points.
#include "fuzz_support.h"
#include "vantage/perception/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("pcd") / "input.pcd";
  fuzz::writeFile(path, data, size);
  PointCloud c;
  if (!fuzz::contract("readPcd", [&] { c = readPcd(path); })) return 0;
  if (c.width < 0 || c.height < 0 ||
      c.points.size() != static_cast<size_t>(c.width) * static_cast<size_t>(c.height))
    fuzz::fail("readPcd: " + std::to_string(c.points.size()) + " points for " +
               std::to_string(c.width) + " x " + std::to_string(c.height));
  return 0;
}
