#pragma once
/// @file pcd.h
/// Point Cloud Data files (PCD v0.7) through PCL's reader and writer: ascii, binary and
/// binary_compressed (LZF, what PCL writes by default for large clouds). No PCL type appears
/// here: clouds are vantage::PointCloud.
#include <cstdint>
#include <filesystem>
#include <vector>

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
/// With `labels` (one per point), the file has a `label` field too (x y z label, PCL's
/// PointXYZL): what a viewer colours a segmentation by.
void writePcd(const std::filesystem::path& path, const PointCloud& cloud,
              PcdEncoding encoding = PcdEncoding::kBinaryCompressed,
              const std::vector<uint32_t>* labels = nullptr);

}  // namespace vantage
