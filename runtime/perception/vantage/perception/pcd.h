#pragma once
/// @file pcd.h
/// Point Cloud Data files (PCD v0.7) through PCL's reader and writer: ascii, binary and
/// binary_compressed (LZF, what PCL writes by default for large clouds). No PCL type appears
/// here: clouds are vantage::PointCloud.
#include <filesystem>

#include "vantage/core/point_cloud.h"

namespace vantage {

/// Reads the x, y, z fields (any other fields are ignored) and VIEWPOINT of a PCD file. An
/// organized cloud keeps its width × height; NaN points stay.
/// @throws Error naming the file and what is wrong: missing, not a PCD, no x/y/z fields, a header
///         whose size does not match the file, or more than 50 million points.
PointCloud readPcd(const std::filesystem::path& path);

enum class PcdEncoding { kBinaryCompressed, kBinary, kAscii };

/// Writes x, y, z and VIEWPOINT (the sensor pose) to `path` (stage it through AtomicOutputs or
/// writeAtomically for an output that appears whole or not at all).
/// @throws Error naming the file when it cannot be written.
void writePcd(const std::filesystem::path& path, const PointCloud& cloud,
              PcdEncoding encoding = PcdEncoding::kBinaryCompressed);

}  // namespace vantage
