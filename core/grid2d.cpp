#include "vantage/core/grid2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage {

std::vector<uint8_t> erodeByDisk(const std::vector<uint8_t>& free, int32_t width, int32_t height,
                                 double cell_m, double radius_m) {
  const int rad = static_cast<int>(std::ceil(radius_m / cell_m));
  // The disk row by row: offsets (di, dj) with |di| <= half[dj + rad] are inside it (the disk is
  // symmetric and shrinks away from its centre row; −1: no cell of that row).
  std::vector<int> half(static_cast<size_t>(2 * rad + 1), -1);
  for (int dj = -rad; dj <= rad; ++dj)
    for (int di = 0; di <= rad; ++di)
      if (std::hypot(di * cell_m, dj * cell_m) <= radius_m + 1e-9) half[dj + rad] = di;
  // Per row, how far along the row the nearest non-free cell lies (a large number: none).
  const int none = std::numeric_limits<int>::max() / 2;
  std::vector<int> near(free.size());
  for (int32_t j = 0; j < height; ++j) {
    const uint8_t* f = free.data() + static_cast<size_t>(j) * width;
    int* d = near.data() + static_cast<size_t>(j) * width;
    int last = none;
    for (int32_t i = 0; i < width; ++i) {
      last = f[i] ? std::min(none, last + 1) : 0;
      d[i] = last;
    }
    last = none;
    for (int32_t i = width - 1; i >= 0; --i) {
      last = f[i] ? std::min(none, last + 1) : 0;
      d[i] = std::min(d[i], last);
    }
  }
  // A cell stays when, in every row the disk covers (inside the grid), the nearest non-free cell
  // lies beyond the disk's half-width there: no non-free cell within radius_m.
  std::vector<uint8_t> out(free.size(), 0);
  for (int32_t j = 0; j < height; ++j)
    for (int32_t i = 0; i < width; ++i) {
      if (!free[static_cast<size_t>(j) * width + i]) continue;
      bool fits = true;
      for (int dj = -rad; dj <= rad && fits; ++dj) {
        const int b = j + dj;
        if (b < 0 || b >= height || half[dj + rad] < 0) continue;
        fits = near[static_cast<size_t>(b) * width + i] > half[dj + rad];
      }
      if (fits) out[static_cast<size_t>(j) * width + i] = free[static_cast<size_t>(j) * width + i];
    }
  return out;
}

}  // namespace vantage
