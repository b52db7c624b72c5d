// map_server PGM + YAML reading, on the real small-house map and on a hand-made one.
#include <gtest/gtest.h>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/map_server.h"

namespace vantage {
namespace {

TEST(MapServer, ReadsHandMadeMapBottomRowFirst) {
  const auto dir = test::scratchDir();
  // 3 x 2 image: top row black (occupied), bottom row white, free, grey.
  std::string pgm = "P5\n# hand made\n3 2\n255\n";
  pgm += std::string{'\0', '\0', '\0'};
  pgm += std::string{'\xfe', '\xfe', '\xcd'};
  test::writeText(dir / "m.pgm", pgm);
  test::writeText(dir / "m.yaml",
                  "image: m.pgm\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\n"
                  "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid2D g = readMapServerYaml(dir / "m.yaml");
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.at(0, 0), OccupancyGrid2D::Cell::kFree);
  EXPECT_EQ(g.at(2, 0), OccupancyGrid2D::Cell::kUnknown);  // 205: p = 0.196, not < free_thresh
  EXPECT_EQ(g.at(1, 1), OccupancyGrid2D::Cell::kOccupied);
  EXPECT_NEAR(g.cellCentreX(0), -0.95, 1e-12);
  EXPECT_NEAR(g.cellCentreY(1), 2.15, 1e-12);
}

TEST(MapServer, RejectsMissingAndBrokenFiles) {
  const auto dir = test::scratchDir();
  EXPECT_THROW(readMapServerYaml(dir / "none.yaml"), Error);
  test::writeText(dir / "bad.yaml", "image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  test::writeText(dir / "bad.pgm", "P5\n10 10\n255\nshort");
  try {
    readMapServerYaml(dir / "bad.yaml");
    FAIL() << "a truncated PGM must not load";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(MapServer, ABundlesPotentialMapReadsNothingOutsideTheBundle) {
  const auto dir = test::scratchDir();
  const auto outside = dir / "elsewhere";
  std::filesystem::create_directories(outside);
  // A valid PGM elsewhere, and a text file whose first line must not reach any message.
  test::writeText(outside / "m.pgm", std::string("P5\n1 1\n255\n") + '\xfe');
  test::writeText(outside / "secret.txt", "root:x:0:0:secret line\n");
  const std::string rest = "\nresolution: 0.1\norigin: [0, 0, 0]\n";
  for (const std::string& image :
       {(outside / "m.pgm").string(), std::string("../m.pgm"), std::string("sub/potential.pgm"),
        (outside / "secret.txt").string(), std::string("/dev/zero")}) {
    test::writeText(dir / "potential.yaml", "image: " + image + rest);
    try {
      readMapServerYaml(dir / "potential.yaml", "potential.pgm");
      FAIL() << image << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("a bundle reads no file outside itself"),
                std::string::npos)
          << e.what();
    }
  }
  // Read as a plain map_server map, the text file is no PGM, and its content is not echoed.
  test::writeText(dir / "plain.yaml", "image: " + (outside / "secret.txt").string() + rest);
  try {
    readMapServerYaml(dir / "plain.yaml");
    FAIL() << "a text file read as a PGM";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("root:x"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a PGM"), std::string::npos) << e.what();
  }
}

TEST(MapServer, DeclaredSizeIsCheckedAgainstTheFileBeforeAllocating) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "m.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  // 99999 x 99999 would be 9.3 GiB; the file holds a few bytes.
  for (const std::string& header :
       {"P5\n99999 99999\n255\n", "P2\n99999 99999\n255\n", "P5\n3000000000 2\n255\n"}) {
    test::writeText(dir / "m.pgm", header + "abc");
    try {
      readMapServerYaml(dir / "m.yaml");
      FAIL() << header << " was accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("bytes after its header") != std::string::npos ||
                  what.find("out of range") != std::string::npos)
          << what;
    }
  }
  // A folder or a FIFO in place of the image is refused before it is opened.
  std::filesystem::create_directories(dir / "folder.pgm");
  test::writeText(dir / "f.yaml", "image: folder.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_THROW(readMapServerYaml(dir / "f.yaml"), Error);
  // An ASCII pixel above maxval is no pixel of this image.
  test::writeText(dir / "m.pgm", "P2\n2 1\n15\n3 99\n");
  EXPECT_THROW(readMapServerYaml(dir / "m.yaml"), Error);
  test::writeText(dir / "m.pgm", "P2\n2 1\n15\n3 15\n");
  const OccupancyGrid2D g = readMapServerYaml(dir / "m.yaml");
  EXPECT_EQ(g.cells.size(), 2u);
  EXPECT_EQ(g.at(1, 0), OccupancyGrid2D::Cell::kFree);  // 15 of 15: white
}

TEST(MapServer, ReadsTheSmallHouseMap) {
  VANTAGE_REQUIRE_SHARED_DATA();
  const auto g = readMapServerYaml(test::sharedData() / "env_small_house/maps/map.yaml");
  EXPECT_EQ(g.width, 500);
  EXPECT_EQ(g.height, 500);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(g.origin_x_m, -12.5);
  size_t occupied = 0;
  for (auto c : g.cells) occupied += c == OccupancyGrid2D::Cell::kOccupied;
  EXPECT_GT(occupied, 1000u);
}

}  // namespace
}  // namespace vantage
