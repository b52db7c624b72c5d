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
