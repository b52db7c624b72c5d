#pragma once
// The bundle's heatmaps (private to precompute).
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/precompute/potential_map.h"
#include "vantage/precompute/strengths.h"
#include "vantage/precompute/viewpoints.h"

namespace vantage {

/// One heatmap: `values` (one per viewpoint grid cell) over the potential map, a colour bar
/// (0 .. vmax) and a title.
void writeHeatmap(const std::filesystem::path& path, const PotentialMap& p, const Viewpoints& vps,
                  const float* values, float vmax, const std::string& title);

/// One heatmap per orientation and the fused one, on one colour scale, into `dir`.
/// @return the file names written.
std::vector<std::string> writeHeatmaps(const std::filesystem::path& dir, const PotentialMap& p,
                                       const Viewpoints& vps, const Strengths& s, bool tilted);

}  // namespace vantage
