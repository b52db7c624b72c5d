#pragma once
/// @file explored_mask.h
/// An explored mask as a file: one uint8 per container cell of a bundle, as .npy (what
/// `vantage plan`, `sim` and `observe` read and write, and numpy loads).
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::config {

/// Reads an explored mask of a bundle with `cells` container cells.
/// @throws Error naming the file, what it holds and what it must hold.
std::vector<uint8_t> readExploredMask(const std::string& path, int64_t cells);

/// Checks, before the work, that an explored mask may be written to `path` (when not empty): an
/// existing explored mask of this bundle is replaced (the loop plan/observe → explored mask),
/// any other existing file only with `overwrite`. @throws Error as checkFileOutput.
void checkMaskOutput(const std::string& path, int64_t cells, bool overwrite);

}  // namespace vantage::config
