#pragma once
/// @file memory.h
/// Dense allocations sized from input files (a map's grid, a world's extent) are checked here
/// before they are made: a size computed in 64 bits against the memory this machine has, refused
/// with the size, its cause and the fix instead of ending in std::bad_alloc.
#include <cstdint>
#include <string>
#include <vector>

namespace vantage {

/// Memory available to this process, bytes: MemAvailable of /proc/meminfo, else the physical
/// memory; VANTAGE_MAX_MEMORY_MB or setMemoryLimitBytes, when set, lower it (for tests and shared
/// machines).
uint64_t availableMemoryBytes();

/// Lowers the memory checkMemory allows to `bytes` (the command line's --max-memory-mb); 0 lifts
/// the limit back to the machine's.
void setMemoryLimitBytes(uint64_t bytes);

/// The most voxels one dense grid may hold (a 200 × 200 × 2.5 m building at 5 cm is 0.8 G):
/// beyond it the passes over every voxel run for hours even where the memory would do.
inline constexpr double kMaxDenseVoxels = 2.0e9;

/// The widest world `vantage map` maps, metres a side: beyond it a world is a mistake (a model
/// posed kilometres away) or needs its region given.
inline constexpr double kMaxWorldExtentM = 1000.0;

/// "1.5 GiB", "320 MiB".
std::string bytesText(double bytes);

/// @param[in] bytes what the allocation would take (a double: products of untrusted sizes).
/// @param[in] what  what is allocated and why it is that big ("the map's grid, 4000 × 4000 × 60
///                  voxels at 0.05 m").
/// @param[in] fix   how to make it smaller, naming option fields (listed in `options`).
/// @throws Error "<what> needs X, more than the Y this machine has available; <fix>".
void checkMemory(double bytes, const std::string& what, const std::string& fix,
                 std::vector<std::string> options = {});

}  // namespace vantage
