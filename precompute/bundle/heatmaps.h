#pragma once
// The bundle's heatmaps (private to precompute).
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/precompute/potential_map.h"
#include "vantage/precompute/strengths.h"
#include "vantage/precompute/viewpoints.h"

namespace vantage {

/// One heatmap per orientation and the fused one, on one colour scale, into `dir`.
/// @return the file names written.
std::vector<std::string> writeHeatmaps(const std::filesystem::path& dir, const PotentialMap& p,
                                       const Viewpoints& vps, const Strengths& s, bool tilted);

}  // namespace vantage
