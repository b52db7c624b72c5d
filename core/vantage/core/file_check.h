#pragma once
/// @file file_check.h
/// Every file vantage reads is untrusted: before it is opened it must be a regular file (a FIFO
/// would block the reader forever, a folder reads as an I/O error, a device has no end), and what
/// is read whole is bounded in size before anything is allocated for it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace vantage {

/// The size of `path`, which must be a regular file (symbolic links are followed).
/// @param[in] what what the file is for ("bundle manifest"), for the message.
/// @throws Error "<path>: <what> does not exist" / "is a folder, not a file" / "is not a regular
///         file (a FIFO, socket or device)".
uint64_t regularFileSize(const std::filesystem::path& path, const std::string& what);

/// The whole of a regular file of at most `max_bytes`.
/// @throws Error as regularFileSize, and "<path>: <what> is N MiB, more than the M MiB such a
///         file can be" when it is larger.
std::string readSmallFile(const std::filesystem::path& path, uint64_t max_bytes,
                          const std::string& what);

/// Closes `out` and checks that all that was written reached the file: a full or read-only disk
/// shows only when the stream's buffer is flushed, after the last write "succeeded".
/// @throws Error "<path>: could not be written (disk full or read-only?)".
void finishWrite(std::ofstream& out, const std::filesystem::path& path);

}  // namespace vantage
