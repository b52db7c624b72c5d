// Uses the installed vantage::perception (and, through it, PCL): a synthetic organized frame of a
// table seen from above with one box standing on it, written as PCD, read back and segmented.
// Usage: tabletop  (prints one line; exit 0 when the box is the one cluster found)
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "vantage/core/error.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/segment.h"

int main() {
  namespace fs = std::filesystem;
  using namespace vantage;
  try {
    // 160 × 120 pixels; the table 1 m from the camera, the box's top 0.1 m above it.
    const int w = 160, h = 120;
    const float f = 130.0f, cx = 79.5f, cy = 59.5f;
    PointCloud c;
    c.width = w;
    c.height = h;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const bool box = u >= 65 && u < 95 && v >= 45 && v < 75;
        const float z = box ? 0.9f : 1.0f;
        c.points.push_back({(u - cx) * z / f, (v - cy) * z / f, z});
      }
    const fs::path pcd =
        fs::temp_directory_path() / ("vantage_tabletop_" + std::to_string(::getpid()) + ".pcd");
    writePcd(pcd, c);
    const PointCloud back = readPcd(pcd);
    fs::remove(pcd);
    const TabletopSegmentation s = segmentTabletop(back);
    std::cout << "tabletop: " << back.size() << " points, plane " << (s.plane_found ? "" : "not ")
              << "found, " << s.clusters.size() << " cluster(s)"
              << (s.clusters.empty()
                      ? ""
                      : ", the first of " + std::to_string(s.clusters.front().size()) + " points")
              << "\n";
    return s.plane_found && s.clusters.size() == 1 ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "tabletop: " << e.what() << "\n";
    return 1;
  }
}
