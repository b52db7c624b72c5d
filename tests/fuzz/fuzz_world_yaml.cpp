// Fuzz target world_yaml: loadWorld (vantage/precompute/world.h) on the input as a scene YAML
// (maps/FORMAT.md): loadSceneYaml, then boundWorld. Beyond the contract: every triangle of the
// world it returns indexes its vertices, and every object's triangles lie inside the mesh.
#include "fuzz_support.h"
#include "vantage/precompute/world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const auto dir = fuzz::subDir("world_yaml", "world");
  const auto path = dir / "world.yaml";
  fuzz::writeFile(path, data, size);
  World w;
  if (!fuzz::contract("loadWorld (scene YAML)", [&] { w = loadWorld(path); })) return 0;
  for (const auto& t : w.mesh.triangles)
    for (const uint32_t v : t)
      if (v >= w.mesh.vertices.size()) fuzz::fail("loadWorld: a triangle indexes no vertex");
  for (const auto& o : w.objects)
    if (uint64_t{o.first_triangle} + o.triangle_count > w.mesh.triangles.size())
      fuzz::fail("loadWorld: object '" + o.name + "' has triangles beyond the mesh");
  return 0;
}
