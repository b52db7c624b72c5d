// Uses each installed library once, end to end: precompute maps and bakes a small world into a
// bundle, runtime loads it and picks the next view, core checks the bundle's files.
// Usage: consumer ROOM_WORLD.yaml  (prints one line; exit 0 on success)
#include <octomap/OcTree.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "vantage/core/bundle_format.h"
#include "vantage/core/error.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/search.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace vantage;
  if (argc != 2) {
    std::cerr << "usage: consumer WORLD.yaml\n";
    return 2;
  }
  try {
    const fs::path dir =
        fs::temp_directory_path() / ("vantage_consumer_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const MapResult m = buildMap(loadWorld(argv[1]), MapOptions{});
    writeOctoMap(*m.tree, dir / "room.bt", true);
    Semantics sem;
    sem.classes.push_back({"table", 0.6, 0.9, 0.1, 10.0});
    const BakeOptions opt;
    const BakeResult r = bake(VoxelMap::fromOcTree(*m.tree), sem, opt);
    // The semantics came from code; the map file stands in for both provenance inputs.
    writeBundle(dir / "bundle", r, opt,
                bundle::provenanceFor(dir / "room.bt", dir / "room.bt", {"consumer"}, "consumer"),
                false);
    const Bundle b = Bundle::load(dir / "bundle");
    const SearchState state(b);
    const Pose2 start{b.positions[0][0], b.positions[0][1], 0.0};
    const Decision d =
        decide(b, state, travelTimes(b, start), start, Policy::kViewpointTime, RobotOptions{});
    const bool intact = bundle::damagedFiles(dir / "bundle", b.manifest).empty();
    fs::remove_all(dir);
    std::cout << "consumer: " << b.cells() << " container cells, " << b.viewpoints()
              << " viewpoints; next view " << d.viewpoint << " adds " << d.new_area_m2 << " m2"
              << (intact ? "; bundle intact" : "; bundle DAMAGED") << "\n";
    return d.viewpoint >= 0 && intact ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
