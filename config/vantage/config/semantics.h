#pragma once
/// @file semantics.h
/// semantics.yaml (maps/semantics.yaml): which containers each object class is found on, the
/// container classes' height and area ranges, and containers drawn by hand.
#include <string>

#include "vantage/precompute/semantics.h"

namespace vantage::config {

/// Reads semantics.yaml (strict: unknown keys are errors; validated by Semantics::isValid).
/// @throws Error naming file, line and key.
Semantics readSemantics(const std::string& path);

}  // namespace vantage::config
