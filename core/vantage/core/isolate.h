#pragma once
/// @file isolate.h
/// Third-party parsers that crash on malformed files (assimp 5.2's COLLADA importer dereferences
/// null on a <float_array> without a count or a scene url that names nothing) are run in a child
/// process: a crash there ends the child, and the caller gets one vantage::Error naming the file
/// instead of losing the whole run to a segmentation fault.
#include <functional>
#include <string>

namespace vantage {

/// Runs `work` in a forked child process and returns the bytes it returned.
///
/// The child runs only `work` and ends with _exit (no destructors, no atexit handlers, so no
/// sanitizer leak check of the third-party code). A vantage::Error or std::exception it throws
/// comes back as a vantage::Error with the same message; a crash (a signal, a sanitizer report,
/// any exit without a result) becomes "<what> crashed (<signal>) ...". The child's signal
/// handlers for crashes are reset to the default, so the tool's own handlers never run in it.
/// The child is limited to `max_seconds` of CPU time (a parser looping forever is killed) and,
/// outside sanitizer builds, to the memory this machine has available.
///
/// @param[in] what        what runs, for messages ("<path>: the mesh importer (assimp)").
/// @param[in] work        the work; it runs in the child only.
/// @param[in] max_bytes   the most bytes the result may have (checked before it is kept).
/// @param[in] max_seconds the child's CPU-time limit.
/// @throws Error as above, and when the child cannot be started (fork or pipe failed).
std::string runIsolated(const std::string& what, const std::function<std::string()>& work,
                        uint64_t max_bytes, unsigned max_seconds = 600);

}  // namespace vantage
