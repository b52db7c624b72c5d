#pragma once
// Shared by the bake tests: a hand-built room, one-viewpoint setups, row sets and Jaccard
// agreement of two V matrices.
#include <octomap/OcTree.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "test_support.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"

namespace vantage {

inline Semantics tableSemantics() {
  Semantics s;
  s.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  s.objects["mug"] = {"table"};
  return s;
}

/// A 4 × 3 × 2 m room at 5 cm, all free above an occupied floor, with boxes added occupied.
struct HandMap {
  kernels::GridGeometry g;
  VoxelMap map;
  HandMap() {
    g.resolution_m = 0.05;
    g.origin_m[0] = 0;
    g.origin_m[1] = 0;
    g.origin_m[2] = -0.05;
    g.size[0] = 80;
    g.size[1] = 60;
    g.size[2] = 41;
    map = VoxelMap(g);
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          if (k == 0)
            map.setOccupied(g.index(i, j, k));
          else
            map.setFree(g.index(i, j, k));
        }
  }
  /// Marks [x0, x1) × [y0, y1) × [z0, z1) occupied (metres, on voxel boundaries). Occupied wins.
  void box(double x0, double x1, double y0, double y1, double z0, double z1) {
    for (int k = g.cellOf(2, z0 + 1e-6); k <= g.cellOf(2, z1 - 1e-6); ++k)
      for (int j = g.cellOf(1, y0 + 1e-6); j <= g.cellOf(1, y1 - 1e-6); ++j)
        for (int i = g.cellOf(0, x0 + 1e-6); i <= g.cellOf(0, x1 - 1e-6); ++i)
          map.setOccupied(g.index(i, j, k));
  }
};

/// One viewpoint at (x, y) with a single orientation yaw.
inline Viewpoints oneViewpoint(double x, double y, double yaw) {
  Viewpoints v;
  v.grid_width = v.grid_height = 1;
  v.positions.push_back({static_cast<float>(x), static_cast<float>(y)});
  v.cell.push_back(0);
  v.yaw_rad.push_back(yaw);
  v.tilt_rad.push_back(0);
  return v;
}

inline std::set<int32_t> row(const CsrPattern& v, int64_t r) {
  return std::set<int32_t>(v.indices.begin() + v.indptr[r], v.indices.begin() + v.indptr[r + 1]);
}

/// |a ∩ b| / |a ∪ b| over all (row, column) pairs; only_a / only_b count the pairs in one only.
inline double jaccard(const CsrPattern& a, const CsrPattern& b, int64_t* only_a, int64_t* only_b) {
  int64_t both = 0, ea = 0, eb = 0;
  for (int64_t r = 0; r < a.rows; ++r) {
    auto x = a.indices.begin() + a.indptr[r], xe = a.indices.begin() + a.indptr[r + 1];
    auto y = b.indices.begin() + b.indptr[r], ye = b.indices.begin() + b.indptr[r + 1];
    while (x != xe || y != ye) {
      if (y == ye || (x != xe && *x < *y)) {
        ++ea;
        ++x;
      } else if (x == xe || *y < *x) {
        ++eb;
        ++y;
      } else {
        ++both;
        ++x;
        ++y;
      }
    }
  }
  if (only_a) *only_a = ea;
  if (only_b) *only_b = eb;
  return both + ea + eb == 0 ? 1.0 : static_cast<double>(both) / (both + ea + eb);
}

constexpr const char* kBuiltInWorlds[] = {"office", "meeting_rooms", "apartment",
                                          "lab",    "library",       "cafeteria"};

/// The worlds an agreement test loops over: all of them, except in the sanitizer build
/// (scripts/sanitize.sh), where code runs ten times slower and the smallest world exercises the
/// same code (the Release suite checks every world).
inline std::vector<const char*> agreementWorlds() {
#if VANTAGE_SANITIZED
  std::cout << "sanitizer build: on meeting_rooms only (the Release tests cover every world)\n";
  return {"meeting_rooms"};
#else
  return {std::begin(kBuiltInWorlds), std::end(kBuiltInWorlds)};
#endif
}

/// The folder of the command line's maps of the built-in worlds (the ctest fixture built_in_maps
/// sets VANTAGE_TEST_MAPS for test_worlds); empty when unset.
inline std::filesystem::path testMapsDir() {
  const char* dir = std::getenv("VANTAGE_TEST_MAPS");
  return dir ? std::filesystem::path(dir) : std::filesystem::path();
}

inline std::filesystem::path builtInMapFile(const std::string& name) {
  return testMapsDir() / (name + ".bt");
}

/// The map of built-in world maps/NAME.yaml: the fixture's, `vantage map` with its default
/// options, which is buildMap's voxel for voxel (MapBuilder.CommandLinesMapIsTheLibrarys, on the
/// office); mapped here, saying so, outside ctest or for a world the fixture does not map (the
/// sanitizer build maps two).
inline std::unique_ptr<octomap::OcTree> builtInWorldTree(const std::string& name) {
  const std::filesystem::path file = builtInMapFile(name);
  if (!testMapsDir().empty() && std::filesystem::exists(file)) return readOctoMap(file);
  std::cout << "no command-line map of " << name << " (VANTAGE_TEST_MAPS: '"
            << testMapsDir().string() << "'): mapping it in this process\n";
  return std::move(
      buildMap(loadWorld(test::sourceDir() / "maps" / (name + ".yaml")), MapOptions{}).tree);
}

/// One built-in world, mapped and prepared for the visibility stage (built once per process).
struct WorldCase {
  VoxelMap map;
  ContainerResult c;
  Viewpoints vps;
  std::vector<int64_t> sample;  ///< every 23rd position
};

inline Semantics builtInSemantics() {
  Semantics sem;
  sem.classes = {{"coffee_table", 0.30, 0.55, 0.35, 4.0},
                 {"table", 0.60, 0.85, 0.2, 12.0},
                 {"counter", 0.85, 1.00, 0.3, 15.0},
                 {"high_table", 1.00, 1.15, 0.15, 4.0}};
  return sem;
}

inline const WorldCase& worldCase(const std::string& name) {
  static std::map<std::string, std::unique_ptr<WorldCase>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<WorldCase>();
    slot->map = VoxelMap::fromOcTree(*builtInWorldTree(name));
    const BakeOptions opt;
    slot->c = extractContainers(slot->map, builtInSemantics(), opt);
    slot->vps = makeViewpoints(buildPotentialMap(slot->map, slot->c, opt), opt);
    for (int64_t p = 0; p < static_cast<int64_t>(slot->vps.positions.size()); p += 23)
      slot->sample.push_back(p);
  }
  return *slot;
}

}  // namespace vantage
