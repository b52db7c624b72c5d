#pragma once
/// @file bundle_writer.h
/// Writes a bake's result as a bundle folder (the format: vantage/core/bundle_format.h).

#include <filesystem>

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
/// @throws Error when `dir` exists and may not be replaced, or its folder is not writable.
void writeBundle(const std::filesystem::path& dir, const BakeResult& result,
                 const BakeOptions& options, const bundle::Provenance& provenance, bool overwrite);

}  // namespace vantage
