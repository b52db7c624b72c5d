#pragma once
/// @file progress.h
/// How long library calls report progress: a callback, never a print.

#include <functional>
#include <string_view>

namespace vantage {

/// Called with a phase name and the fraction done in [0, 1]. May be empty (no reports).
using ProgressFn = std::function<void(std::string_view phase, double fraction)>;

}  // namespace vantage
