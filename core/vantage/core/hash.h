#pragma once
/// @file hash.h
/// Provenance of every output: SHA-256 (OpenSSL) of files and strings, as lowercase hex, and the
/// time an output was made.

#include <filesystem>
#include <string>
#include <string_view>

namespace vantage {

std::string sha256Hex(std::string_view data);
/// Whether `text` is a SHA-256 as sha256Hex writes it: 64 lowercase hex digits.
bool isSha256Hex(std::string_view text);
/// @throws Error when the file cannot be read.
std::string sha256File(const std::filesystem::path& path);
/// The current time, UTC, ISO 8601 (2026-12-15T10:40:00Z).
std::string utcNow();

}  // namespace vantage
