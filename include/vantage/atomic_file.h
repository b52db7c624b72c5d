#pragma once
/// @file atomic_file.h
/// Outputs appear whole or not at all: write to a temporary path beside the target, then rename.

#include <filesystem>
#include <functional>

namespace vantage {

/// Calls write(tmp) with a temporary path in the target's folder, then renames tmp to `target`.
/// When write throws or the rename fails, the temporary is removed and nothing is left behind.
/// @param[in] overwrite whether an existing `target` may be replaced.
/// @throws Error when the folder does not exist or is not writable, when `target` exists and
///         overwrite is false, or whatever write throws.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write,
                     bool overwrite);

/// A temporary path beside `target` (same folder, so rename() stays atomic).
std::filesystem::path temporarySibling(const std::filesystem::path& target);

}  // namespace vantage
