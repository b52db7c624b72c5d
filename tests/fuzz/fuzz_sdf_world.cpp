// Fuzz target sdf_world: loadWorld (vantage/precompute/world.h) on the input as a Gazebo .world
// (SDF): loadSdfWorld, then boundWorld. The model and resource paths are emptied (no environment
// variable, HOME in the scratch folder) so that only the input decides what is read. Beyond the
// contract: every triangle indexes a vertex, and every object's triangles lie inside the mesh.
#include <cstdlib>

#include "fuzz_support.h"
#include "vantage/precompute/world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const auto dir = [] {
    for (const char* v : {"GAZEBO_MODEL_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH",
                          "GAZEBO_RESOURCE_PATH", "GZ_FUEL_CACHE_PATH", "IGN_FUEL_CACHE_PATH"})
      ::unsetenv(v);
    ::setenv("HOME", fuzz::subDir("sdf_world", "home").c_str(), 1);
    return fuzz::subDir("sdf_world", "worlds");  // its ../models is the scratch folder's (none)
  }();
  const auto path = dir / "input.world";
  fuzz::writeFile(path, data, size);
  World w;
  if (!fuzz::contract("loadWorld (SDF)", [&] { w = loadWorld(path); })) return 0;
  for (const auto& t : w.mesh.triangles)
    for (const uint32_t v : t)
      if (v >= w.mesh.vertices.size()) fuzz::fail("loadWorld: a triangle indexes no vertex");
  for (const auto& o : w.objects)
    if (uint64_t{o.first_triangle} + o.triangle_count > w.mesh.triangles.size())
      fuzz::fail("loadWorld: object '" + o.name + "' has triangles beyond the mesh");
  return 0;
}
