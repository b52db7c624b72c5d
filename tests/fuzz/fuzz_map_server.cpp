// Fuzz target map_server: readMapServerYaml (vantage/core/map_server.h). Input: the YAML, then
// optionally a NUL byte and the image, written beside it as image.pgm (the seeds' YAML names it).
// Read both as a map_server map and as a bundle's potential map (image confined to image.pgm).
// Beyond the contract: the grid it returns has width × height cells.
#include <algorithm>

#include "fuzz_support.h"
#include "vantage/core/map_server.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const auto dir = fuzz::subDir("map_server", "map");
  const uint8_t* nul = std::find(data, data + size, uint8_t{0});
  fuzz::writeFile(dir / "map.yaml", data, static_cast<size_t>(nul - data));
  std::error_code ec;
  std::filesystem::remove(dir / "image.pgm", ec);
  if (nul != data + size)
    fuzz::writeFile(dir / "image.pgm", nul + 1, static_cast<size_t>(data + size - nul - 1));
  OccupancyGrid2D g;
  // As a bundle reads its potential map too: the image must then be image.pgm beside the YAML.
  OccupancyGrid2D confined;
  if (fuzz::contract("readMapServerYaml(bundle)",
                     [&] { confined = readMapServerYaml(dir / "map.yaml", "image.pgm"); }) &&
      confined.cells.size() !=
          static_cast<size_t>(confined.width) * static_cast<size_t>(confined.height))
    fuzz::fail("readMapServerYaml(bundle): cells do not fill the grid");
  if (!fuzz::contract("readMapServerYaml", [&] { g = readMapServerYaml(dir / "map.yaml"); }))
    return 0;
  if (g.width < 0 || g.height < 0 ||
      g.cells.size() != static_cast<size_t>(g.width) * static_cast<size_t>(g.height))
    fuzz::fail("readMapServerYaml: " + std::to_string(g.cells.size()) + " cells for " +
               std::to_string(g.width) + " x " + std::to_string(g.height));
  return 0;
}
