#pragma once
// Paths for tests: the source tree, the shared third-party data (tests that need it skip with a
// visible message when it is absent), the vantage binary, and per-test scratch folders.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace vantage::test {

inline std::filesystem::path sourceDir() { return VANTAGE_SOURCE_DIR; }
inline std::filesystem::path sharedData() { return VANTAGE_SHARED_DATA; }
inline bool haveSharedData() { return std::filesystem::exists(sharedData() / "SOURCES.md"); }

#define VANTAGE_REQUIRE_SHARED_DATA()                                                   \
  do {                                                                                  \
    if (!::vantage::test::haveSharedData())                                             \
      GTEST_SKIP() << "shared data not found at " << ::vantage::test::sharedData()      \
                   << " (set -DVANTAGE_SHARED_DATA=...); skipping this real-data test"; \
  } while (0)

/// A fresh, empty folder for one test.
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "vantage-tests" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Sets an environment variable for one scope (restores or unsets it on the way out).
struct ScopedEnv {
  std::string name;
  std::string old;
  bool had;
  ScopedEnv(std::string n, const std::string& value) : name(std::move(n)) {
    const char* o = std::getenv(name.c_str());
    had = o != nullptr;
    if (had) old = o;
    setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had)
      setenv(name.c_str(), old.c_str(), 1);
    else
      unsetenv(name.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
};

inline void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

}  // namespace vantage::test
