#pragma once
/// @file explored_mask.h
/// An explored mask as a file: one uint8 per container cell of a bundle, as .npy (what
/// `vantage plan`, `sim` and `observe` read and write, and numpy loads), with a record beside it,
/// MASK.npy.json, naming the bundle it belongs to (its manifest's SHA-256), the command and
/// vantage's version. The record is what makes a file recognisably a mask vantage wrote: only
/// such a file is ever replaced (so a copy of viewpoints.npy, or any other .npy, is never
/// overwritten by a mask), and a mask of another bundle is never read as this one's.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vantage {
class AtomicOutputs;
class Bundle;
}  // namespace vantage

namespace vantage::config {

/// The record beside the mask `path`: path + ".json".
std::filesystem::path maskRecordPath(const std::string& path);

/// Reads an explored mask of `b`: a uint8 .npy of b.cells() values. A mask made by numpy (no
/// record) is taken on its size alone; one whose record names another bundle is refused.
/// @throws Error naming the file, what it holds and what it must hold.
std::vector<uint8_t> readExploredMask(const std::string& path, const Bundle& b);

/// Checks, before the work, that an explored mask may be written to `path` (when not empty): a
/// new file may; an existing one when it is `input`, the mask this command reads (with
/// readExploredMask, which checks it is this bundle's: the loop plan/observe --explored M
/// --write-explored M updates it in place), or
/// else only when it is a mask vantage wrote (its record says so) and `overwrite` is set. Any
/// other file, a copy of a bundle's array among them, is never replaced; nor is a record
/// (MASK.npy.json) vantage did not write.
/// @throws Error naming the file and the fix (the fix with overwrite lists it in options()).
void checkMaskOutput(const std::string& path, const Bundle& b, bool overwrite,
                     const std::string& input = {});

/// Stages the mask and its record into `outs` (they appear together); the mask is read back by
/// readExploredMask before it is staged. `provenance` (command, version, time) goes into the
/// record beside the bundle's identity and the count of explored cells.
void stageExploredMask(AtomicOutputs* outs, const std::string& path, const Bundle& b,
                       const std::vector<uint8_t>& mask, nlohmann::json provenance);

}  // namespace vantage::config
