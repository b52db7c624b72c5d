#pragma once
/// @file hash.h
/// SHA-256 (OpenSSL) of files and strings, as lowercase hex: the provenance of every output.

#include <filesystem>
#include <string>
#include <string_view>

namespace vantage {

std::string sha256Hex(std::string_view data);
/// @throws Error when the file cannot be read.
std::string sha256File(const std::filesystem::path& path);

}  // namespace vantage
