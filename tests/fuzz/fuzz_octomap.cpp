// Fuzz target octomap: readOctoMap (vantage/precompute/octomap_io.h) on the input as a .bt or
// .ot file (the first line decides), then computeMapStats and VoxelMap::fromOcTree, what
// `vantage bake` and `vantage info` do with a map.
#include <octomap/OcTree.h>

#include "fuzz_support.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/voxel_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("octomap") / "input.bt";
  fuzz::writeFile(path, data, size);
  fuzz::contract("readOctoMap + VoxelMap::fromOcTree", [&] {
    std::string type;
    const auto tree = readOctoMap(path, &type);
    if (!tree) fuzz::fail("readOctoMap returned no tree");
    (void)computeMapStats(*tree);
    (void)VoxelMap::fromOcTree(*tree);
  });
  return 0;
}
