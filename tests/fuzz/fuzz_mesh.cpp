// Fuzz target mesh: loadMeshFile (vantage/precompute/world.h, assimp) on the input as a mesh.
// Byte 0 picks the format by extension (byte 0 % 3: .obj, .stl, .dae); the rest is the file.
//
// loadMeshFile caches meshes by path for the life of the process, so every input gets a file
// name of its own (a counter), removed after: the same name would return the first input's
// mesh for every later one. (The cache keeps each mesh that loaded, so memory grows with the
// run: a few kB per accepted input.) Beyond the contract: every triangle indexes a vertex.
#include <string>

#include "fuzz_support.h"
#include "vantage/precompute/world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".obj", ".stl", ".dae"};
  static uint64_t counter = 0;
  const auto path =
      fuzz::scratchDir("mesh") / ("mesh" + std::to_string(counter++) + kExtensions[data[0] % 3]);
  fuzz::writeFile(path, data + 1, size - 1);
  fuzz::contract("loadMeshFile", [&] {
    const TriangleMesh& m = loadMeshFile(path);
    for (const auto& t : m.triangles)
      for (const uint32_t v : t)
        if (v >= m.vertices.size()) fuzz::fail("loadMeshFile: a triangle indexes no vertex");
  });
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
