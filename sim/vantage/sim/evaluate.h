#pragma once
// Comparing policies on the expected time to find (issue 31): stratified starts, paired ratios
// with a bootstrap confidence interval over starts, and the find-probability curve P(found by t).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "vantage/runtime/bundle.h"

namespace vantage::sim {

/// `n` start poses spread over the navigable positions reachable from `from`: the positions in
/// serpentine order of 1 m blocks, cut into n runs of equal count, one position drawn in each
/// (seeded), yaw drawn too. Fewer when fewer positions are reachable.
std::vector<Pose2> stratifiedStarts(const Bundle& b, const Pose2& from, int n, uint64_t seed);

/// The mean of `values` and its bootstrap 95% interval (percentile, `resamples` draws of the
/// values with replacement, seeded): {mean, low, high}.
std::array<double, 3> bootstrapMean(const std::vector<double>& values, uint64_t seed,
                                    int resamples = 4000);

/// P(found by t) curves, one per series (name, probabilities at `t_s`), as a line plot.
void plotFindCurves(const std::string& title, const std::vector<double>& t_s,
                    const std::vector<std::pair<std::string, std::vector<double>>>& series,
                    const std::string& png);

}  // namespace vantage::sim
