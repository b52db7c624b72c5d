#pragma once
/// @file provenance.h
/// What the records beside maps and bundles say about where they came from.
#include <string>

namespace vantage {
class Bundle;
}

namespace vantage::config {

/// When the record of the map bundle `b` was baked from (MAP.bt.json, written by `vantage map`)
/// says that map was made from another world than `world`: a warning saying so (one line, no
/// prefix). "" when it was made from `world`, or when the map or its record cannot be found.
std::string otherWorldWarning(const Bundle& b, const std::string& world);

}  // namespace vantage::config
