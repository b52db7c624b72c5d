// The coverage ceiling on hand-built rooms whose answer follows from the geometry: a table
// seen, above the camera, out of range, outside the frustum, occluded, cut off from the start.
#include <gtest/gtest.h>

#include "bake_fixtures.h"
#include "vantage/precompute/coverage.h"

namespace vantage {
namespace {

/// The hand room with a 1.0 × 1.0 m table (top at 0.75 m) centred at (cx, cy).
HandMap roomWithTable(double cx = 2.0, double cy = 1.5) {
  HandMap h;
  h.box(cx - 0.5, cx + 0.5, cy - 0.5, cy + 0.5, 0.0, 0.75);
  return h;
}

BakeOptions options() {
  BakeOptions o;
  o.floor_height_m = 0.0;
  return o;
}

int64_t unseen(const CoverageReport& r, Unseen u) { return r.unseen[static_cast<int>(u)]; }

TEST(Coverage, ATableBelowTheCameraIsSeenWhole) {
  const HandMap h = roomWithTable();
  const BakeResult r = bake(h.map, tableSemantics(), options());
  ASSERT_EQ(r.coverage.cells, 400);  // 1 m² at 5 cm
  EXPECT_EQ(r.coverage.visible, 400);
  EXPECT_DOUBLE_EQ(r.coverage.ceiling(), 1.0);
  EXPECT_TRUE(r.coverage.advice(options()).empty());
  ASSERT_EQ(r.coverage.containers.size(), 1u);
  EXPECT_EQ(r.coverage.containers[0].visible, 400);
}

TEST(Coverage, ACameraBelowTheTopSeesNothingAndSaysRaiseIt) {
  const HandMap h = roomWithTable();
  BakeOptions o = options();
  o.camera_height_m = 0.5;
  const BakeResult r = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(r.coverage.visible, 0);
  EXPECT_EQ(unseen(r.coverage, Unseen::kAboveCamera), 400);
  EXPECT_NEAR(r.coverage.highest_unseen_top_m, 0.75, 1e-6);
  const auto advice = r.coverage.advice(o);
  ASSERT_EQ(advice.size(), 1u);
  EXPECT_NE(advice[0].find("raise camera_height_m"), std::string::npos) << advice[0];
  EXPECT_NE(advice[0].find("100%"), std::string::npos) << advice[0];
  // Level with the camera: a top at 0.75 m seen from 0.76 m is edge-on from everywhere the
  // robot can stand (the 5° incidence limit needs it within 0.11 m of the table's edge cells).
  o.camera_height_m = 0.76;
  const BakeResult level = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(level.coverage.visible, 0);
  EXPECT_EQ(unseen(level.coverage, Unseen::kAboveCamera), 400);
}

TEST(Coverage, AShortRangeCameraCannotReachTheTable) {
  const HandMap h = roomWithTable();
  BakeOptions o = options();
  // Reach: 0.3 m × the corner ray's factor (1.27 for the Kinect's field of view) = 0.38 m. A
  // 0.4 m robot radius keeps every position 0.4 m from the table's side, √(0.4² + 0.25²) =
  // 0.47 m from the nearest cell: out of reach.
  o.camera.min_range_m = 0.1;
  o.camera.max_range_m = 0.3;
  o.robot_radius_m = 0.4;
  const BakeResult r = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(r.coverage.visible, 0);
  EXPECT_EQ(unseen(r.coverage, Unseen::kOutOfRange), 400);
  EXPECT_NE(r.coverage.advice(o)[0].find("max_range_m"), std::string::npos);
}

TEST(Coverage, ACameraPitchedUpNeverHasTheTableInItsImage) {
  const HandMap h = roomWithTable();
  BakeOptions o = options();
  o.camera_pitch_down_deg = -40;  // looks 18° to 62° above the horizon
  const BakeResult r = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(r.coverage.visible, 0);
  EXPECT_EQ(unseen(r.coverage, Unseen::kOutsideFrustum), 400);
  EXPECT_NE(r.coverage.advice(o)[0].find("tilts_deg"), std::string::npos);
}

TEST(Coverage, ARingWallTallerThanTheCameraOccludesTheTable) {
  HandMap h = roomWithTable();
  // 0.1 m thick, 1.5 m tall, 0.1 m from the table on every side: no robot fits inside it.
  h.box(1.4, 2.6, 0.9, 1.0, 0, 1.5);
  h.box(1.4, 2.6, 2.0, 2.1, 0, 1.5);
  h.box(1.4, 1.5, 0.9, 2.1, 0, 1.5);
  h.box(2.5, 2.6, 0.9, 2.1, 0, 1.5);
  const BakeResult r = bake(h.map, tableSemantics(), options());
  EXPECT_EQ(r.coverage.visible, 0);
  EXPECT_EQ(unseen(r.coverage, Unseen::kOccluded), 400);
  EXPECT_NE(r.coverage.advice(options())[0].find("occluded"), std::string::npos);
}

TEST(Coverage, ATableSeenOnlyFromTheOtherSideOfAWallIsCutOff) {
  HandMap h = roomWithTable(3.2, 1.5);
  h.box(1.5, 1.6, 0, 3.0, 0, 2.0);  // the full height of the map: two rooms, no door
  BakeOptions o = options();
  o.start_positions_m = {{0.7, 1.5}};  // the west room
  const BakeResult r = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(r.coverage.visible, 0);
  EXPECT_EQ(unseen(r.coverage, Unseen::kCutOff), 400);
  EXPECT_LT(r.coverage.positions_reachable, r.coverage.positions);
  EXPECT_NE(r.coverage.region.find("1 start pose"), std::string::npos) << r.coverage.region;
  EXPECT_NE(r.coverage.advice(o)[0].find("robot_radius_m"), std::string::npos);
  // Starting in the east room, or without a start (the east room is the larger), it is seen.
  o.start_positions_m = {{3.0, 0.5}};
  EXPECT_EQ(bake(h.map, tableSemantics(), o).coverage.visible, 400);
  o.start_positions_m.clear();
  const BakeResult largest = bake(h.map, tableSemantics(), o);
  EXPECT_EQ(largest.coverage.visible, 400);
  EXPECT_NE(largest.coverage.region.find("largest"), std::string::npos);
}

TEST(Coverage, TheReportIsJson) {
  const HandMap h = roomWithTable();
  BakeOptions o = options();
  o.camera_height_m = 0.5;
  const std::string j = bake(h.map, tableSemantics(), o).coverage.json();
  EXPECT_NE(j.find("\"ceiling\":0.0"), std::string::npos) << j;
  EXPECT_NE(j.find("\"above_camera\":{\"area_m2\":1.0"), std::string::npos) << j;
}

}  // namespace
}  // namespace vantage
