// The vantage command line end to end: bad input gives one clear line, a non-zero exit and no
// output; good input gives a map whose record matches independent hashes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"
#include "vantage/hash.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun vantage(const std::string& args, const fs::path& dir) {
  CliRun r;
  const std::string cmd = std::string("cd '") + dir.string() + "' && '" + VANTAGE_BINARY + "' " +
                          args + " 2> stderr.txt";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(dir / "stderr.txt");
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  fs::remove(dir / "stderr.txt");
  return r;
}

/// Exactly one line on stderr, starting "vantage: error:", containing `what`.
void expectOneLineError(const CliRun& r, const std::string& what) {
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("vantage: error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const std::string kRoom = (test::sourceDir() / "tests/data/room.yaml").string();

TEST(Cli, MapsAWorldAndRecordsWhatMadeIt) {
  const fs::path dir = test::scratchDir();
  const CliRun r = vantage("map '" + kRoom + "' -o room.bt -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"room.bt", "room.bt.json"}));
  std::ifstream meta(dir / "room.bt.json");
  const auto j = nlohmann::json::parse(meta);
  EXPECT_EQ(j["options"]["resolution_m"], 0.05);
  EXPECT_EQ(j["inputs"][0]["sha256"], sha256File(kRoom));
  const CliRun info = vantage("info room.bt --json", dir);
  ASSERT_EQ(info.code, 0) << info.err;
  const auto s = nlohmann::json::parse(info.out);
  EXPECT_EQ(s["resolution_m"], 0.05);
  EXPECT_GT(s["occupied_voxels"].get<int64_t>(), 1000);
  EXPECT_EQ(s["provenance"]["world"]["name"], "test_room");
  // Refuses to overwrite without --force, and leaves the old map alone.
  const std::string before = sha256File(dir / "room.bt");
  expectOneLineError(vantage("map '" + kRoom + "' -o room.bt -q", dir), "--force");
  EXPECT_EQ(sha256File(dir / "room.bt"), before);
  EXPECT_EQ(vantage("map '" + kRoom + "' -o room.bt -q --force", dir).code, 0);
  const CliRun world = vantage("info '" + kRoom + "'", dir);
  EXPECT_EQ(world.code, 0);
  EXPECT_NE(world.out.find("table"), std::string::npos);
}

TEST(Cli, BadInputIsOneLineNonZeroAndLeavesNothing) {
  const fs::path dir = test::scratchDir();
  test::writeText(dir / "unknown_key.yaml",
                  "vantage_world: 1\nname: t\nobjects:\n  - {class: table, box: {size: [1,1,1]}, "
                  "colour: red}\n");
  test::writeText(dir / "wrong_type.yaml",
                  "vantage_world: 1\nname: t\nobjects:\n  - {class: table, box: {size: big}}\n");
  fs::copy_file(test::sourceDir() / "tests/data/broken.obj", dir / "broken.obj");
  test::writeText(dir / "bad_mesh.yaml",
                  "vantage_world: 1\nname: t\nobjects:\n  - {class: table, mesh: {path: broken.obj}}\n");
  test::writeText(dir / "unresolved.world",
                  "<sdf version='1.6'><world name='w'><include><uri>model://nowhere</uri>"
                  "</include></world></sdf>\n");
  test::writeText(dir / "not_a_map.bt", "just text\n");
  test::writeText(dir / "truncated.bt", "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.05\ndata\n\x01");
  test::writeText(dir / "bad_config.yaml", "map:\n  resolutoin_m: 0.1\n");
  const auto before = filesIn(dir);

  expectOneLineError(vantage("map missing.yaml -o out.bt -q", dir), "does not exist");
  expectOneLineError(vantage("map unknown_key.yaml -o out.bt -q", dir), "unknown key 'colour'");
  expectOneLineError(vantage("map wrong_type.yaml -o out.bt -q", dir), "box size");
  expectOneLineError(vantage("map bad_mesh.yaml -o out.bt -q", dir), "broken.obj");
  expectOneLineError(vantage("map unresolved.world -o out.bt -q", dir), "model://nowhere");
  expectOneLineError(vantage("info not_a_map.bt", dir), "not an OctoMap file");
  expectOneLineError(vantage("info truncated.bt", dir), "truncated");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.bt -q --config bad_config.yaml", dir),
                     "unknown key 'map.resolutoin_m'");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.bt -q --resolution -1", dir),
                     "resolution_m");
  expectOneLineError(vantage("map '" + kRoom + "' -o no/such/folder/out.bt -q", dir),
                     "does not exist");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.png -q", dir), ".bt");
  const CliRun unknown = vantage("map '" + kRoom + "' -o out.bt --frobnicate", dir);
  EXPECT_EQ(unknown.code, 2);
  expectOneLineError(unknown, "frobnicate");
  EXPECT_EQ(filesIn(dir), before);  // nothing written, nothing half-written
}

}  // namespace
}  // namespace vantage
