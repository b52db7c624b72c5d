#pragma once
// What every fuzz target shares: a per-process scratch folder, writing the input to a file, and
// the contract each loader is held to: it returns or throws vantage::Error; any other exception
// is a bug, reported by abort() (which libFuzzer and the replay test both report as a crash).
#include <cxxabi.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <typeinfo>

#include "vantage/core/error.h"

namespace vantage::fuzz {

namespace fs = std::filesystem;

/// $TMPDIR (else /tmp)/vantage-fuzz-NAME-PID, made on first use and removed at a normal exit.
inline const fs::path& scratchDir(const char* name) {
  static const fs::path dir = [name] {
    const char* tmp = std::getenv("TMPDIR");
    fs::path d = fs::path(tmp && *tmp ? tmp : "/tmp") /
                 ("vantage-fuzz-" + std::string(name) + "-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove_all(d, ec);
    fs::create_directories(d);
    static const fs::path for_exit = d;
    std::atexit([] {
      std::error_code e;
      fs::remove_all(for_exit, e);
    });
    return d;
  }();
  return dir;
}

/// scratchDir(name)/sub, made on first use.
inline fs::path subDir(const char* name, const std::string& sub) {
  const fs::path d = scratchDir(name) / sub;
  fs::create_directories(d);
  return d;
}

inline void writeFile(const fs::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}
inline void writeFile(const fs::path& path, std::string_view text) {
  writeFile(path, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

/// A file's bytes ("" when it cannot be read).
inline std::string readFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Copies through streams, not fs::copy_file: libstdc++'s copy_file does not restart its
/// sendfile when libFuzzer's timer signal interrupts it (EINTR, "Interrupted system call", seen
/// in CI); the streams' reads and writes are restarted.
inline void copyFile(const fs::path& from, const fs::path& to) { writeFile(to, readFile(from)); }

inline std::string typeName(const std::type_info& t) {
  int status = 0;
  char* name = abi::__cxa_demangle(t.name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : t.name();
  std::free(name);
  return out;
}

/// A violated expectation of the target itself (a loader returned something inconsistent).
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// The loader being run, for the terminate handler's message.
inline const char*& currentLoader() {
  static const char* name = "the loader";
  return name;
}

/// An exception that no handler takes ends in std::terminate before the stack is unwound, so the
/// crash's stack trace (libFuzzer, ASan) shows where it was thrown. This handler names it first.
[[noreturn]] inline void onTerminate() {
  std::string what = "(no active exception)";
  if (const std::type_info* t = abi::__cxa_current_exception_type()) {
    what = typeName(*t) + ", not vantage::Error";
    try {
      throw;
    } catch (const std::exception& e) {
      what += ": " + std::string(e.what());
    } catch (...) {
    }
  }
  std::fprintf(stderr, "fuzz: %s threw %s\n", currentLoader(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Runs `f` under the contract: a vantage::Error is an accepted outcome; any other exception is
/// not caught here, so it reaches std::terminate (onTerminate: its type and what(), then abort).
/// @return whether f returned (false: it threw vantage::Error).
template <typename F>
bool contract(const char* loader, F&& f) {
  static const bool installed = [] {
    std::set_terminate(onTerminate);
    // Allocations sized from the input are checked against this (vantage/core/memory.h): below
    // libFuzzer's -malloc_limit_mb=1024, so a refused size is an Error, not an out-of-memory.
    ::setenv("VANTAGE_MAX_MEMORY_MB", "512", 0);
    return true;
  }();
  (void)installed;
  currentLoader() = loader;
  try {
    f();
    return true;
  } catch (const vantage::Error&) {
    return false;
  }
}

}  // namespace vantage::fuzz
