#pragma once
/// @file problem_io.h
/// A dense bake problem on disk (`vantage bake --export-grid DIR`), for running the GPU backend
/// where none of the bake's dependencies are installed (bench/gpu_check). One folder:
///   problem.txt         grid, camera, options and provenance, one "key value..." per line
///   occupied.npy, unknown.npy   brick words (uint64, kernels/occupancy_view.h)
///   axes.npy            float64 [O, 9]: right, down, forward per orientation
///   cameras.npy         float32 [P, 3]: camera centre per viewpoint position
///   targets.npy         float32 [M, 3]: container cell top-face centres
///   boxes.npy           int64 [B, 2] (first, count) and boxes_xy.npy float32 [B, 4] (xy bounds)
///   expected_indptr.npy, expected_indices.npy   V computed on the CPU (cpu-dda), CSR
#include <filesystem>
#include <string>

#include "vantage/densebake/problem.h"

namespace vantage::densebake {

/// Writes the folder atomically (a temporary folder, then a rename); replaces an existing one
/// only when `overwrite`. `provenance` lines (command, input hashes) go into problem.txt.
void writeProblem(const std::filesystem::path& dir, const Problem& p, const CsrPattern& expected,
                  const std::string& provenance, bool overwrite);

/// Whether `dir` holds an export written by writeProblem (so it may be replaced).
bool isProblemFolder(const std::filesystem::path& dir);

/// @throws vantage::Error naming the file when something is missing or inconsistent.
Problem readProblem(const std::filesystem::path& dir, CsrPattern* expected);

}  // namespace vantage::densebake
