// The potential location map (paper Fig. 3) and the floor its heights are measured from.
#include "vantage/precompute/potential_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/grid2d.h"
#include "vantage/precompute/containers.h"

namespace vantage {

double detectFloorHeight(const VoxelMap& map) {
  const auto& g = map.grid();
  std::vector<int64_t> count(static_cast<size_t>(g.size[2]), 0);
  for (int32_t j = 0; j < g.size[1]; ++j)
    for (int32_t i = 0; i < g.size[0]; ++i)
      for (int32_t k = 0; k + 1 < g.size[2]; ++k)
        if (map.occupied(g.index(i, j, k))) {
          while (k + 1 < g.size[2] && map.occupied(g.index(i, j, k + 1))) ++k;  // top of the run
          if (k + 1 < g.size[2] && map.free(g.index(i, j, k + 1))) ++count[k];
          break;
        }
  const auto best = std::max_element(count.begin(), count.end()) - count.begin();
  if (count[best] == 0) throw Error("the map has no horizontal surface to take as the floor");
  return g.origin_m[2] + (best + 1) * g.resolution_m;
}

PotentialMap buildPotentialMap(const VoxelMap& map, const ContainerResult& containers,
                               const BakeOptions& opt) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  PotentialMap p;
  p.width = g.size[0];
  p.height = g.size[1];
  p.resolution_m = r;
  p.origin_x_m = g.origin_m[0];
  p.origin_y_m = g.origin_m[1];
  const size_t n = static_cast<size_t>(p.width) * p.height;
  p.cells.assign(n, PotentialMap::Cell::kUnknown);
  p.labels.assign(n, 0);
  const int32_t k0 = std::max(0, g.cellOf(2, opt.floor() + opt.obstacle_min_height_m));
  const int32_t k1 = std::min(g.size[2] - 1, g.cellOf(2, opt.floor() + opt.obstacle_max_height_m));
  for (int32_t j = 0; j < p.height; ++j)
    for (int32_t i = 0; i < p.width; ++i) {
      int occ = 0, fre = 0;
      for (int32_t k = k0; k <= k1; ++k) {
        const int64_t idx = g.index(i, j, k);
        occ += map.occupied(idx);
        fre += map.free(idx);
      }
      // Occupied: anything in the robot's height band. Free: no obstacle and most of the band
      // seen free. Otherwise unknown.
      auto& c = p.cells[p.at(i, j)];
      if (occ > 0)
        c = PotentialMap::Cell::kOccupied;
      else if (k1 >= k0 && 2 * fre >= (k1 - k0 + 1))
        c = PotentialMap::Cell::kFree;
    }
  for (size_t t = 0; t < containers.targets.points.size(); ++t) {
    const auto& pt = containers.targets.points[t];
    const int32_t i = g.cellOf(0, pt[0]), j = g.cellOf(1, pt[1]);
    if (i < 0 || j < 0 || i >= p.width || j >= p.height) continue;
    p.cells[p.at(i, j)] = PotentialMap::Cell::kContainer;
    p.labels[p.at(i, j)] = containers.targets.container[t];
  }
  // Navigable: free, and no occupied, container or unknown cell within the robot radius.
  std::vector<uint8_t> free(n);
  for (size_t c = 0; c < n; ++c) free[c] = p.cells[c] == PotentialMap::Cell::kFree;
  p.navigable = erodeByDisk(free, p.width, p.height, r, opt.robot_radius_m);
  return p;
}

}  // namespace vantage
