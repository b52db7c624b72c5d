#pragma once
/// @file strengths.h
/// The viewpoint-strength tensors (paper Fig. 4).

#include <vector>

#include "vantage/core/sparse.h"
#include "vantage/precompute/viewpoints.h"

namespace vantage {

/// S[o][y][x] = |cells seen from (x, y, o)| · r² / TotalA on the viewpoint grid, NaN where no
/// viewpoint is; and the fused map max_o S.
struct Strengths {
  int orientations = 0, width = 0, height = 0;
  std::vector<float> s;      ///< [orientations, height, width]
  std::vector<float> fused;  ///< [height, width]
};
Strengths computeStrengths(const CsrPattern& v, const Viewpoints& vps, double cell_area_m2,
                           double total_area_m2);

}  // namespace vantage
