#pragma once
/// @file bundle_writer.h
/// Writes a bake's result as a bundle folder (the format: vantage/core/bundle_format.h).

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "vantage/core/bundle_format.h"
#include "vantage/precompute/bake.h"

namespace vantage {

/// Writes the bundle folder atomically (a temporary folder beside it, then a rename): the
/// manifest (provenance, options, sizes, timings and every file's SHA-256), the potential map,
/// labels, containers, viewpoints, targets, strengths, V and Vᵀ, and one heatmap per orientation
/// plus the fused one (one colour scale).
/// @param[in] provenance must name the map and its SHA-256 (bundle::provenanceFor).
/// @param[in] overwrite  whether an existing bundle at `dir` may be replaced (a folder that is not
///                       a bundle never is).
/// Before the rename the staged folder is read back: by `read_back` when given (the runtime's
/// Bundle::load, which precompute cannot call), else by the format's own checks (its manifest,
/// every hash, every derived quantity: bundle::readManifest, damagedFiles, checkDerived), so a
/// bundle no reader takes never lands.
/// @throws Error when `dir` exists and may not be replaced, or its folder is not writable, or the
///         staged bundle does not read back.
using StagedCheck = std::function<void(const std::filesystem::path& staged)>;
void writeBundle(const std::filesystem::path& dir, const BakeResult& result,
                 const BakeOptions& options, const bundle::Provenance& provenance, bool overwrite,
                 const StagedCheck& read_back = {});

/// The start poses (x, y) that `vantage map` recorded beside `map` (MAP.bt.json), or none when
/// there is no such record or it has none.
std::vector<std::array<double, 2>> mapStartPositions(const std::filesystem::path& map);

/// What bakeFiles() reads and writes.
struct BakeFiles {
  std::filesystem::path map;         ///< OctoMap .bt or .ot
  std::filesystem::path semantics;   ///< semantics.yaml (read by the caller; hashed here)
  std::filesystem::path out;         ///< the bundle folder
  bool overwrite = false;            ///< replace an existing bundle at `out` (never anything else)
  std::vector<std::string> command;  ///< who asked (the command line, "python: vantage.bake(...)")
  /// Called once the map is read (its voxel grid, seconds it took), before the bake.
  std::function<void(const VoxelMap&, double)> on_map_loaded;
  /// A bake sharded over ranks (bake --mpi): only rank 0 checks and writes the bundle; the other
  /// ranks compute their rows of V, send them and return an incomplete result.
  const BakeShard* shard = nullptr;
  /// The bundle's own reader, run on the staged folder before it lands (writeBundle).
  StagedCheck read_back;
};

/// The whole of `vantage bake`, as the command line and the Python module run it: checks the
/// options and the output before any work, reads the map, bakes with `semantics` (the file
/// files.semantics, as the caller read it), and writes the bundle atomically with its provenance
/// (map and semantics hashes).
/// @throws Error for bad options, an output that may not be replaced, an unreadable input, or any
///         stage's error.
BakeResult bakeFiles(const BakeFiles& files, const Semantics& semantics, const BakeOptions& options,
                     const ProgressFn& progress = {});

}  // namespace vantage
