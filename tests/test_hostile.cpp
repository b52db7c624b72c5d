// Files vantage reads are untrusted (issue 14): .npy headers that claim more than the file holds,
// bundles whose arrays were edited (with their hashes updated, so only validation stands in the
// way), manifests edited by hand, grids sized to exhaust memory, FIFOs and folders in place of
// files. Each is refused with one message naming the file and what is wrong — before any array
// is used, and before anything big is allocated.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "hand_bundle.h"
#include "test_support.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/isolate.h"
#include "vantage/core/memory.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/search.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::HandBundle;

/// What loading `f` throws as vantage::Error ("" when it loads); any other exception fails.
template <typename F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// An .npy file with this header dict and `data_bytes` bytes of zeros after it.
void writeRawNpy(const fs::path& p, const std::string& dict, size_t data_bytes,
                 size_t pad_to = 64) {
  std::string header = dict;
  const size_t total = 10 + header.size() + 1;
  if (pad_to) header.append((pad_to - total % pad_to) % pad_to, ' ');
  header += '\n';
  std::ofstream out(p, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(header.size() & 0xff),
                       static_cast<char>(header.size() >> 8)};
  out.write(len, 2);
  out << header << std::string(data_bytes, '\0');
}

TEST(Npy, HostileHeadersAreRefusedBeforeAnythingIsAllocated) {
  const fs::path d = test::scratchDir();
  const auto npy = [&](const std::string& dict, size_t bytes, size_t pad = 64) {
    writeRawNpy(d / "a.npy", dict, bytes, pad);
    const std::string read = refusal([&] { readNpy(d / "a.npy"); });
    const std::string mapped = refusal([&] { MappedNpy(d / "a.npy", "<f4"); });
    EXPECT_NE(read.find(d.string() + "/a.npy: "), std::string::npos) << read;
    return read + " | " + mapped;
  };
  // 2^62 elements: the product overflows 64 bits once multiplied by the element size.
  const std::string huge =
      npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4611686018427387904,), }", 16);
  EXPECT_NE(huge.find("truncated .npy data"), std::string::npos) << huge;
  EXPECT_NE(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1000, 1000), }", 16)
                .find("the file holds 16 bytes"),
            std::string::npos);
  EXPECT_NE(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (-3,), }", 16).find("shape"),
            std::string::npos);
  EXPECT_NE(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999,), }", 0)
                .find("fit 64 bits"),
            std::string::npos);
  EXPECT_NE(npy("{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", 16).find("dtype"),
            std::string::npos);
  EXPECT_NE(npy("{'descr': '\x01\x02', 'fortran_order': False, 'shape': (2,), }", 16).find("'??'"),
            std::string::npos)
      << "binary bytes must not be echoed back";
  EXPECT_NE(npy("{'descr': '<f4', 'shape': (2,), }", 8).find("fortran_order"), std::string::npos);
  // Data that does not start on its element size (a header padded to 3) cannot be mapped.
  writeRawNpy(d / "a.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", 8, 3);
  EXPECT_NE(refusal([&] { MappedNpy(d / "a.npy", "<f4"); }).find("not aligned"), std::string::npos);
  // A header length past the end of the file.
  std::ofstream(d / "b.npy", std::ios::binary).write("\x93NUMPY\x01\x00\xff\xff{", 11);
  EXPECT_NE(refusal([&] { readNpy(d / "b.npy"); }).find("truncated or corrupt .npy header"),
            std::string::npos);
  // A folder and a FIFO (which would block a reader forever) are not files.
  EXPECT_NE(refusal([&] { readNpy(d); }).find("is a folder"), std::string::npos);
  ASSERT_EQ(::mkfifo((d / "fifo.npy").c_str(), 0600), 0);
  EXPECT_NE(refusal([&] { MappedNpy(d / "fifo.npy"); }).find("not a regular file"),
            std::string::npos);
  // A well-formed array still reads.
  writeNpy<float>(d / "ok.npy", {2, 2}, {1, 2, 3, 4});
  EXPECT_EQ(readNpy(d / "ok.npy").count(), 4);
  EXPECT_EQ(MappedNpy(d / "ok.npy", "<f4").as<float>()[3], 4.0f);
}

/// A small bundle: a 4 × 3 grid, two orientations, six cells on containers 1 and 2.
HandBundle smallBundle() {
  HandBundle h{4, 3, 2, {"....", ".#..", "...."}, 6};
  h.v = {{0, 1}, {2}, {1, 3, 4}, {}, {5}, {0, 5}};
  h.targets = {{{1.0f, 1.0f, 0.7f, 1.0f}}, {{1.05f, 1.0f, 0.7f, 1.0f}}, {{1.1f, 1.0f, 0.7f, 1.0f}},
               {{2.0f, 2.0f, 0.7f, 2.0f}}, {{2.05f, 2.0f, 0.7f, 2.0f}}, {{2.1f, 2.0f, 0.7f, 2.0f}}};
  return h;
}

/// Edits the manifest as JSON, then records the hash of file `name` (when given) and seals the
/// manifest again, as a careful forger would: only the reader's validation stands in the way.
void reseal(const fs::path& dir, const std::string& name,
            const std::function<void(nlohmann::json&)>& edit = {}) {
  nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  if (edit) edit(m);
  if (!name.empty()) m["files_sha256"][name] = sha256File(dir / name);
  m.erase("manifest_sha256");
  m["manifest_sha256"] =
      sha256Hex(m.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  std::ofstream(dir / "manifest.json") << m.dump(2);
}

/// Rewrites one .npy of a bundle (the edit made, then its hash recorded as the bake would).
template <typename T>
void editArray(const fs::path& dir, const std::string& name, const std::function<void(T*)>& edit,
               const std::vector<int64_t>& shape = {}) {
  const NpyArray a = readNpy(dir / name);
  std::vector<T> values(a.as<T>(), a.as<T>() + a.count());
  edit(values.data());
  writeNpy(dir / name, shape.empty() ? a.shape : shape, values);
  reseal(dir, name);
}

TEST(BundleReader, RefusesEditedArraysWhoseHashesWereUpdated) {
  const auto fresh = [](const char* name) {
    return smallBundle().write(test::scratchDir() / name);
  };
  {
    const fs::path dir = fresh("ok");
    const Bundle b = Bundle::load(dir);
    EXPECT_EQ(b.cells(), 6);
    EXPECT_EQ(b.viewpoints(), 22);
  }
  struct Case {
    const char* what;
    std::function<void(const fs::path&)> edit;
    const char* expected;
  };
  const std::vector<Case> cases = {
      // V's packed rows (hand_bundle.h packs smallBundle's v): row 0 {0, 1} is bytes 0-2
      // (count 2, then 0, 0), row 1 {2} bytes 3-4 (1, 2), row 2 {1, 3, 4} bytes 5-8.
      {"a column index past the cells",
       [](const fs::path& d) {
         editArray<uint8_t>(d, "visibility_rows.npy", [](uint8_t* v) { v[4] = 6; });
       },
       "visibility_rows.npy is not packed rows of 6 columns (row 1: a column past the last (5))"},
      {"a varint cut off by the row's end",
       [](const fs::path& d) {
         editArray<uint8_t>(d, "visibility_rows.npy", [](uint8_t* v) { v[4] = 0x82; });
       },
       "row 1: entry 0 is cut off or malformed"},
      {"an entry count past the row's bytes",
       [](const fs::path& d) {
         editArray<uint8_t>(d, "visibility_rows.npy", [](uint8_t* v) { v[3] = 5; });
       },
       "row 1: entry 1 is cut off or malformed"},
      {"bytes left after a row's entries",
       [](const fs::path& d) {
         editArray<uint8_t>(d, "visibility_rows.npy", [](uint8_t* v) { v[3] = 0; });
       },
       "row 1: bytes are left after its 0 entries"},
      {"row offsets that decrease",
       [](const fs::path& d) {
         editArray<int64_t>(d, "visibility_offsets.npy", [](int64_t* p) { p[2] = 0; });
       },
       "row 1: its offset decreases or runs past the bytes"},
      {"row offsets past the bytes",
       [](const fs::path& d) {
         editArray<int64_t>(d, "visibility_t_offsets.npy", [](int64_t* p) { p[6] = 1 << 30; });
       },
       "row offsets do not run from 0 to its"},
      {"a Vt that is not V's transpose",
       [](const fs::path& d) {
         // Vᵀ's row 0 (the viewpoints seeing cell 0) {0, 5} becomes {3, 8}.
         editArray<uint8_t>(d, "visibility_t_rows.npy", [](uint8_t* v) { v[1] = 3; });
       },
       "is not the transpose of"},
      {"a container id past the manifest's",
       [](const fs::path& d) {
         editArray<float>(d, "targets.npy", [](float* t) { t[4 * 2 + 3] = 7; });
       },
       "cell 2 names container 7"},
      {"a cell far outside the map",
       [](const fs::path& d) {
         editArray<float>(d, "targets.npy", [](float* t) { t[0] = 1e30f; });
       },
       "cell 0 lies outside the map"},
      {"a NaN viewpoint",
       [](const fs::path& d) {
         editArray<float>(d, "viewpoints.npy", [](float* v) { v[4] = std::nanf(""); });
       },
       "holds a NaN"},
      {"a position's orientations apart",
       [](const fs::path& d) {
         editArray<float>(d, "viewpoints.npy", [](float* v) { v[3] = 2.5f; });
       },
       "row 1 breaks the layout"},
      {"two positions in one grid cell",
       [](const fs::path& d) {
         editArray<float>(d, "viewpoints.npy", [](float* v) { v[6] = v[9] = 0.5f; });
       },
       "two positions in one grid cell"},
      {"a shape that is not the manifest's",
       [](const fs::path& d) {
         editArray<float>(d, "targets.npy", [](float*) {}, {8, 3});
       },
       "does not hold the manifest's 6 container cells"},
      {"bytes after an array's data",
       [](const fs::path& d) {
         std::ofstream(d / "viewpoints.npy", std::ios::app | std::ios::binary)
             << std::string(4096, '\0');
         reseal(d, "viewpoints.npy");
       },
       "viewpoints.npy: .npy file holds 4.0 KiB after its data"},
      {"strengths of another grid",
       [](const fs::path& d) {
         editArray<float>(d, "strength.npy", [](float*) {}, {2, 4, 3});
       },
       "strength.npy is not orientations × grid height × grid width"},
      {"a fused strength of another grid",
       [](const fs::path& d) {
         editArray<float>(d, "strength_fused.npy", [](float*) {}, {4, 3});
       },
       "strength_fused.npy is not grid height × grid width"},
      {"a container list that is not JSON",
       [](const fs::path& d) {
         std::ofstream(d / "containers.json") << "{not json";
         reseal(d, "containers.json");
       },
       "containers.json: is not a container list"},
      {"a container list with a wrong id",
       [](const fs::path& d) {
         std::ofstream(d / "containers.json") << R"({"containers": [{"id": "x"}, {"id": 2}]})";
         reseal(d, "containers.json");
       },
       "container 1: 'id' must be a whole number 1 to 2"},
      {"a container list of another bundle",
       [](const fs::path& d) {
         std::ofstream(d / "containers.json") << R"({"containers": []})";
         reseal(d, "containers.json");
       },
       "lists 0 containers, the manifest 2"},
      {"a file left out of the manifest's hashes",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["files_sha256"].erase("viewpoints.npy"); });
       },
       "viewpoints.npy has no hash in manifest.json"},
      {"no hashes at all",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["files_sha256"] = nlohmann::json::object(); });
       },
       "has no hash in manifest.json"},
      {"a file name outside the bundle",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["files_sha256"]["../../../../dev/zero"] = "0"; });
       },
       "names a file outside the bundle ('../../../../dev/zero')"},
      {"a negative container area",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["sizes"]["total_area_m2"] = -1; });
       },
       "sizes.total_area_m2"},
      {"a potential map whose image lies outside the bundle",
       [](const fs::path& d) {
         const fs::path elsewhere = d.parent_path() / "elsewhere.pgm";
         fs::copy_file(d / "potential.pgm", elsewhere, fs::copy_options::overwrite_existing);
         std::ofstream(d / "potential.yaml")
             << "image: " << elsewhere.string() << "\nresolution: 0.1\norigin: [0, 0, 0]\n";
         reseal(d, "potential.yaml");
       },
       "its image must be potential.pgm beside it"},
      {"a potential map that declares more pixels than it holds",
       [](const fs::path& d) {
         std::ofstream(d / "potential.pgm") << "P5\n99999 99999\n255\n" << std::string(12, 'x');
         reseal(d, "potential.pgm");
       },
       "potential.pgm: PGM declares 99999 x 99999 pixels but holds 12 bytes"},
      // Forged but consistent (issue 34, class 4): every hash and the seal recomputed, so only
      // the checks of derived quantities against what they derive from stand in the way.
      {"viewpoints reversed",
       [](const fs::path& d) {
         const NpyArray a = readNpy(d / "viewpoints.npy");
         std::vector<float> v(a.as<float>(), a.as<float>() + a.count());
         const size_t cols = static_cast<size_t>(a.shape[1]), rows = v.size() / cols;
         std::vector<float> r(v.size());
         for (size_t i = 0; i < rows; ++i)
           std::copy_n(v.begin() + static_cast<std::ptrdiff_t>((rows - 1 - i) * cols), cols,
                       r.begin() + static_cast<std::ptrdiff_t>(i * cols));
         writeNpy(d / "viewpoints.npy", a.shape, r);
         reseal(d, "viewpoints.npy");
       },
       "viewpoints.npy orientation 0 is not the manifest's"},
      {"every yaw set to 0",
       [](const fs::path& d) {
         editArray<float>(d, "viewpoints.npy", [](float* v) {
           for (int i = 0; i < 22; ++i) v[3 * i + 2] = 0;
         });
       },
       "orientation 1 is not the manifest's"},
      {"positions in reverse row order",
       [](const fs::path& d) {
         // Positions 0 and 1 (cells (0,0) and (1,0)) swapped, each with its two orientations.
         editArray<float>(d, "viewpoints.npy", [](float* v) {
           for (int k = 0; k < 6; ++k) std::swap(v[k], v[6 + k]);
         });
       },
       "breaks the order"},
      {"a position moved off its cell's centre",
       [](const fs::path& d) {
         editArray<float>(d, "viewpoints.npy", [](float* v) { v[0] = v[3] = 0.9f; });
       },
       "is not at its grid cell's centre"},
      {"a position on a blocked cell of the potential map",
       [](const fs::path& d) {
         std::string pgm = "P5\n4 3\n255\n" + std::string(12, '\xfe');
         pgm[pgm.size() - 4] = 0;  // the bottom row's first pixel (x 0, y 0): occupied
         std::ofstream(d / "potential.pgm", std::ios::binary) << pgm;
         reseal(d, "potential.pgm");
       },
       "holds position 0 on no free cell of the potential map"},
      {"a map resolution of 1e300",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["map"]["resolution_m"] = 1e300; });
       },
       "'map.resolution_m' must be 0.001 to 1 m"},
      {"a floor 1e9 m up",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["floor_height_m"] = 1e9; });
       },
       "'floor_height_m' must lie within the map's heights"},
      {"a total area of 0",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["sizes"]["total_area_m2"] = 0; });
       },
       "'sizes.total_area_m2' is not sizes.targets × map.resolution_m²"},
      {"container areas × 100",
       [](const fs::path& d) {
         nlohmann::json c = nlohmann::json::parse(std::ifstream(d / "containers.json"));
         for (auto& k : c["containers"]) k["area_m2"] = k["area_m2"].get<double>() * 100;
         std::ofstream(d / "containers.json") << c.dump();
         reseal(d, "containers.json");
       },
       "container 1: 'area_m2' 0.750000 is not its 3 cells × map.resolution_m²"},
      {"outlines 50 m away",
       [](const fs::path& d) {
         nlohmann::json c = nlohmann::json::parse(std::ifstream(d / "containers.json"));
         for (auto& k : c["containers"])
           for (auto& q : k["outline_m"]) q[0] = q[0].get<double>() + 50;
         std::ofstream(d / "containers.json") << c.dump();
         reseal(d, "containers.json");
       },
       "container 1: cell 0 lies outside its outline"},
      {"targets moved off their containers",
       [](const fs::path& d) {
         editArray<float>(d, "targets.npy", [](float* t) { t[4 * 3 + 1] += 1.0f; });
       },
       "container 2: cell 3 lies outside its outline"},
      {"every target raised by 1 m",
       [](const fs::path& d) {
         editArray<float>(d, "targets.npy", [](float* t) {
           for (int i = 0; i < 6; ++i) t[4 * i + 2] += 1.0f;
         });
       },
       "container 1: its cells' median height above the floor is"},
      {"strengths of +inf",
       [](const fs::path& d) {
         editArray<float>(d, "strength.npy", [](float* s) { s[0] = INFINITY; });
       },
       "strength.npy at viewpoint 0 is not what V gives"},
      {"strengths that are not V's",
       [](const fs::path& d) {
         editArray<float>(d, "strength.npy", [](float* s) { s[0] = 0.5f; });
       },
       "strength.npy at viewpoint 0 is not what V gives"},
      {"a fused strength that is not the largest",
       [](const fs::path& d) {
         editArray<float>(d, "strength_fused.npy", [](float* s) { s[0] = 0.0f; });
       },
       "strength_fused.npy is not the largest strength over orientations"},
      {"a 3D map grid no bake makes",
       [](const fs::path& d) {
         reseal(d, "", [](nlohmann::json& m) { m["map"]["grid"]["size"] = {65536, 65537, 44}; });
       },
       "map.grid.size"},
  };
  for (const Case& c : cases) {
    const fs::path dir = fresh("edited");
    c.edit(dir);
    const std::string why = refusal([&] { Bundle::load(dir); });
    EXPECT_NE(why.find(c.expected), std::string::npos) << c.what << ": " << why;
    // With the fix: bake again (or, for an .npy file numpy could write, write it again).
    EXPECT_TRUE(why.find("re-run vantage bake") != std::string::npos ||
                why.find("re-create it") != std::string::npos)
        << c.what << ": " << why;
  }
}

TEST(BundleReader, TheManifestIsCoveredByItsOwnHash) {
  const fs::path dir = smallBundle().write(test::scratchDir() / "b");
  nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  ASSERT_TRUE(m.contains("manifest_sha256"));
  m["sizes"]["total_area_m2"] = 99.0;  // an edit by hand, the hash left as it was
  std::ofstream(dir / "manifest.json") << m.dump(2);
  EXPECT_NE(refusal([&] { Bundle::load(dir); }).find("manifest.json was modified"),
            std::string::npos);
  m.erase("manifest_sha256");
  std::ofstream(dir / "manifest.json") << m.dump(2);
  EXPECT_NE(refusal([&] { Bundle::load(dir); }).find("manifest.json has no hash of its own"),
            std::string::npos);
}

TEST(BundleReader, AGridSizedToExhaustMemoryIsRefusedWithItsSize) {
  const fs::path dir = smallBundle().write(test::scratchDir() / "b");
  nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  m["sizes"]["viewpoint_grid"]["width"] = 65536;
  m["sizes"]["viewpoint_grid"]["height"] = 65537;
  std::ofstream(dir / "manifest.json") << m.dump(2);
  BundleLoadOptions unchecked;
  unchecked.verify_hashes = false;  // as if the hash had been updated too
  // The files' lengths refuse it before anything grid-sized is allocated, whatever memory the
  // machine has (it cost 16.8 GB and 18-31 s before the strengths' shapes vouched for the grid).
  for (const uint64_t limit : {uint64_t{1} << 30, uint64_t{0}}) {
    setMemoryLimitBytes(limit);
    const std::string why = refusal([&] { Bundle::load(dir, unchecked); });
    EXPECT_NE(why.find("strength.npy is not orientations × grid height × grid width"),
              std::string::npos)
        << why;
  }
  setMemoryLimitBytes(0);
}

TEST(BundleReader, FifosAndFoldersInPlaceOfFilesAreRefusedNotWaitedOn) {
  const fs::path dir = smallBundle().write(test::scratchDir() / "b");
  fs::remove(dir / "targets.npy");
  ASSERT_EQ(::mkfifo((dir / "targets.npy").c_str(), 0600), 0);
  BundleLoadOptions unchecked;
  unchecked.verify_hashes = false;
  EXPECT_NE(refusal([&] { Bundle::load(dir, unchecked); }).find("not a regular file"),
            std::string::npos);
  fs::remove(dir / "manifest.json");
  fs::create_directory(dir / "manifest.json");
  EXPECT_NE(refusal([&] { Bundle::load(dir); }).find("is a folder, not a file"), std::string::npos);
}

// runIsolated (vantage/core/isolate.h): what the child returns or throws comes back; a crash, a
// result larger than allowed and a loop past the time limit are each one message.
TEST(Isolate, ResultsErrorsAndCrashesOfTheChild) {
  EXPECT_EQ(runIsolated(
                "w", [] { return std::string("abc\0def", 7); }, 100),
            std::string("abc\0def", 7));
  try {
    runIsolated(
        "w", []() -> std::string { throw Error("f.dae: mesh could not be loaded: x"); }, 100);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.dae: mesh could not be loaded: x");
  }
  const auto message = [](const std::function<std::string()>& work, unsigned seconds = 60) {
    try {
      runIsolated("f.dae: the importer", work, 100, seconds);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([]() -> std::string {
              std::raise(SIGSEGV);
              return "";
            }).find("f.dae: the importer crashed (Segmentation fault) on this file"),
            std::string::npos);
  EXPECT_NE(message([]() -> std::string { std::abort(); }).find("crashed (Aborted)"),
            std::string::npos);
  EXPECT_NE(message([] { return std::string(1000, 'x'); }).find("produced more than 100 bytes"),
            std::string::npos);
  EXPECT_NE(message(
                []() -> std::string {
                  for (volatile uint64_t i = 0;; i = i + 1) {
                  }
                },
                1)
                .find("ran past its time limit"),
            std::string::npos);
  // The parent goes on: a second call works.
  EXPECT_EQ(runIsolated(
                "w", [] { return std::string("ok"); }, 100),
            "ok");
}

TEST(AtomicWrite, TemporariesOfKilledRunsAreRemovedByTheNextRun) {
  const fs::path d = test::scratchDir();
  // A process that has ended: its pid names no process now (until reused, which a test run of a
  // few milliseconds does not see).
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path target = d / "out.bt";
  const fs::path dead = d / ("out.bt.tmp-" + std::to_string(child) + "-0");
  const fs::path dead_folder = d / ("out.bt.tmp-" + std::to_string(child) + "-3");
  const fs::path live = d / ("out.bt.tmp-" + std::to_string(::getppid()) + "-0");
  const fs::path other = d / "out.bt.tmp-notes";
  for (const auto& p : {dead, live, other}) test::writeText(p, "x");
  fs::create_directories(dead_folder / "inner");
  writeAtomically(
      target, [](const fs::path& tmp) { test::writeText(tmp, "map"); }, false);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_folder));
  EXPECT_TRUE(fs::exists(live)) << "a temporary of a running process is its own";
  EXPECT_TRUE(fs::exists(other)) << "not one of our temporaries";
  EXPECT_TRUE(fs::exists(target));
}

TEST(AtomicWrite, AReplacedFolderIsExchangedInOneStep) {
  const fs::path d = test::scratchDir();
  const fs::path out = d / "bundle";
  fs::create_directories(out);
  test::writeText(out / "mark", "old");
  const auto ours = [](const fs::path& p) { return fs::exists(p / "mark"); };
  AtomicOutputs outputs(true);
  outputs.folder(
      out, [](const fs::path& tmp) { test::writeText(tmp / "mark", "new"); }, ours);
  outputs.commit();
  std::ifstream in(out / "mark");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "new");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 1) << "the old folder and the temporary are gone";
}

}  // namespace
}  // namespace vantage
