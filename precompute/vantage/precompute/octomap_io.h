#pragma once
/// @file octomap_io.h
/// Reading, checking, describing and writing OctoMap files (.bt binary, .ot full).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace octomap {
class OcTree;
}

namespace vantage {

/// What a map holds. Voxel counts are at the finest resolution (a pruned leaf at depth d stands
/// for 8^(16-d) voxels); unknown = voxels of the known bounding box that are neither.
struct MapStats {
  std::string tree_type;  ///< id in the file header (OcTree, ColorOcTree, ...)
  double resolution_m = 0;
  double min_m[3] = {0, 0, 0}, max_m[3] = {0, 0, 0};  ///< bounds of the known voxels
  int64_t nodes = 0;                                  ///< inner + leaf nodes
  int64_t occupied_leaves = 0, free_leaves = 0;
  int64_t occupied_voxels = 0, free_voxels = 0, unknown_voxels = 0;
  uint64_t memory_bytes = 0;  ///< OcTree::memoryUsage()
  uint64_t file_bytes = 0;
};

/// Reads a .bt or .ot file as an occupancy OcTree (a ColorOcTree's colours are dropped).
/// Checks the header and that the whole tree was read.
/// @param[out] tree_type the id the file declares (may be null).
/// @throws Error naming the file and the problem: missing, not an OctoMap, truncated, ...
std::unique_ptr<octomap::OcTree> readOctoMap(const std::filesystem::path& path,
                                             std::string* tree_type = nullptr);

/// Statistics of a tree (walks every leaf).
MapStats computeMapStats(const octomap::OcTree& tree);

/// Writes a .bt (or .ot, by extension of `format_path`) to `path` as it is (no temporary): the
/// body of an atomic write (vantage/core/atomic_write.h). @throws Error when the write fails.
void writeOctoMapFile(const octomap::OcTree& tree, const std::filesystem::path& path,
                      const std::filesystem::path& format_path);

/// MAP.bt.json: the record `vantage map` writes beside a map (options, inputs, start poses). It
/// holds the map's own SHA-256 (`map_sha256`), so a record left from another map (an interrupted
/// run, a map replaced by hand) is never taken for this one's.
struct MapRecord {
  std::string json;     ///< the record's text; empty when there is none or it does not fit
  std::string problem;  ///< why a record that exists is not used; empty when there is none
};
MapRecord readMapRecord(const std::filesystem::path& map);

/// Writes a .bt (or .ot, by extension) atomically.
/// @throws Error when the folder is not writable or the target exists and !overwrite.
void writeOctoMap(const octomap::OcTree& tree, const std::filesystem::path& path, bool overwrite);

}  // namespace vantage
