#include "vantage/core/grid2d.h"

#include <cmath>
#include <utility>

namespace vantage {

std::vector<uint8_t> erodeByDisk(const std::vector<uint8_t>& free, int32_t width, int32_t height,
                                 double cell_m, double radius_m) {
  const int rad = static_cast<int>(std::ceil(radius_m / cell_m));
  std::vector<std::pair<int, int>> disk;
  for (int dj = -rad; dj <= rad; ++dj)
    for (int di = -rad; di <= rad; ++di)
      if (std::hypot(di * cell_m, dj * cell_m) <= radius_m + 1e-9) disk.emplace_back(di, dj);
  std::vector<uint8_t> out = free;
  for (int32_t j = 0; j < height; ++j)
    for (int32_t i = 0; i < width; ++i) {
      if (free[static_cast<size_t>(j) * width + i]) continue;
      for (auto [di, dj] : disk) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < width && b < height)
          out[static_cast<size_t>(b) * width + a] = 0;
      }
    }
  return out;
}

}  // namespace vantage
