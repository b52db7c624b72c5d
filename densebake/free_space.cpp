#include "vantage/densebake/free_space.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "parallel_for.h"

namespace vantage::densebake {

FreeSpace::FreeSpace(const kernels::GridGeometry& grid, const int lo[3], const int hi[3],
                     const std::function<void(int j, int k, int i0, int n, uint8_t* out)>& row,
                     size_t max_bytes) {
  double extent = 1.0;
  for (int a = 0; a < 3; ++a) {
    lo_[a] = std::clamp(lo[a], 0, grid.size[a]);
    n_[a] = std::max(0, std::clamp(hi[a], 0, grid.size[a]) - lo_[a]);
    extent = std::max({extent, std::fabs(grid.origin_m[a]),
                       std::fabs(grid.origin_m[a] + grid.size[a] * grid.resolution_m)});
  }
  // Float coordinates (Embree's scene, the targets) are off by half an ulp of the largest one;
  // intersection tests by a few more.
  pad_m_ = 1e-5 + 4 * FLT_EPSILON * extent;
  inv_r_ = 1.0 / grid.resolution_m;
  for (int a = 0; a < 3; ++a) {
    low_[a] = grid.origin_m[a] + lo_[a] * grid.resolution_m + pad_m_;
    high_[a] = grid.origin_m[a] + lo_[a] * grid.resolution_m - pad_m_;
  }
  if (!n_[0] || !n_[1] || !n_[2]) return;
  const size_t cells = static_cast<size_t>(n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1);
  if (cells > max_bytes / sizeof(int32_t)) return;
  sum_.assign(cells, 0);
  // Layer k + 1 of the table first holds layer k's own 2D prefix sums...
  detail::parallelFor(n_[2], 0, 1, [&](int64_t kb, int64_t ke) {
    std::vector<uint8_t> blocks(static_cast<size_t>(n_[0]));
    for (auto k = static_cast<int>(kb); k < ke; ++k)
      for (int j = 0; j < n_[1]; ++j) {
        row(lo_[1] + j, lo_[2] + k, lo_[0], n_[0], blocks.data());
        int32_t* out = sum_.data() + at(1, j + 1, k + 1);
        const int32_t* below = sum_.data() + at(1, j, k + 1);
        int32_t run = 0;
        for (int i = 0; i < n_[0]; ++i) {
          run += blocks[static_cast<size_t>(i)] != 0;
          out[i] = run + below[i];
        }
      }
  });
  // ...then each layer adds the one below it, a stretch of the plane per task.
  const int64_t plane = static_cast<int64_t>(n_[0] + 1) * (n_[1] + 1);
  detail::parallelFor(plane, 0, 4096, [&](int64_t b, int64_t e) {
    for (int k = 2; k <= n_[2]; ++k) {
      int32_t* layer = sum_.data() + k * plane;
      const int32_t* below = layer - plane;
      for (int64_t x = b; x < e; ++x) layer[x] += below[x];
    }
  });
}

bool FreeSpace::boxClear(const double lo[3], const double hi[3]) const {
  return blockingIn(lo, hi) == 0;
}

int64_t FreeSpace::blockingIn(const double lo[3], const double hi[3]) const {
  if (empty()) return -1;
  int v0[3], v1[3];
  for (int a = 0; a < 3; ++a) {
    // Every voxel whose closed cube meets the padded box (a face on its boundary included; the
    // pad, thousands of ulps, dwarfs the rounding of a product against a quotient).
    const double f0 = std::floor((lo[a] - low_[a]) * inv_r_);
    const double f1 = std::floor((hi[a] - high_[a]) * inv_r_);
    if (!(f0 >= 0 && f1 < n_[a])) return -1;  // outside the table (or NaN): not known
    v0[a] = static_cast<int>(f0);
    v1[a] = static_cast<int>(f1) + 1;
  }
  const int32_t* s = sum_.data();
  return int64_t{s[at(v1[0], v1[1], v1[2])]} - s[at(v0[0], v1[1], v1[2])] -
         s[at(v1[0], v0[1], v1[2])] - s[at(v1[0], v1[1], v0[2])] + s[at(v0[0], v0[1], v1[2])] +
         s[at(v0[0], v1[1], v0[2])] + s[at(v1[0], v0[1], v0[2])] - s[at(v0[0], v0[1], v0[2])];
}

int64_t FreeSpace::runBlocking(const kernels::PairTest& t, const double c[3],
                               const kernels::TargetRun& run) const {
  const double drop = c[2] - run.hi[2];
  if (empty() || !(drop >= kMinDrop_m)) return -1;
  // Segment q ends eps (c_z − z_q) / d_q above its cell (occlusionSegmentEnd): at least this
  // much above the lowest cell, d_q being at most the distance to the bounds' far corner.
  double far2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double e = std::max(std::fabs(run.lo[a] - c[a]), std::fabs(run.hi[a] - c[a]));
    far2 += e * e;
  }
  const double lowest = run.lo[2] + t.target_epsilon_m * drop / std::sqrt(far2);
  // Each segment is a convex combination of c and its cell: inside this box.
  const double lo[3] = {std::min(c[0], run.lo[0]), std::min(c[1], run.lo[1]), lowest};
  const double hi[3] = {std::max(c[0], run.hi[0]), std::max(c[1], run.hi[1]), c[2]};
  return blockingIn(lo, hi);
}

bool FreeSpace::segmentClear(const double a[3], const double b[3]) const {
  const double lo[3] = {std::min(a[0], b[0]), std::min(a[1], b[1]), std::min(a[2], b[2])};
  const double hi[3] = {std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])};
  return boxClear(lo, hi);
}

bool FreeSpace::enabled() {
  const char* env = std::getenv("VANTAGE_FREE_SPACE");
  return !(env && std::strcmp(env, "0") == 0);
}

}  // namespace vantage::densebake
