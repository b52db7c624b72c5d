// Gazebo SDF import of the two shared worlds, checked against SOURCES.md and the small house's
// own 2D map (made by a simulated TurtleBot3 in Gazebo: independent of this importer).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <iostream>
#include <set>

#include "map_checks.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/map_server.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/world.h"

namespace vantage {
namespace {

const WorldObject* find(const World& w, const std::string& prefix) {
  for (const auto& o : w.objects)
    if (o.name.rfind(prefix, 0) == 0) return &o;
  return nullptr;
}

class SharedWorlds : public ::testing::Test {
 protected:
  void SetUp() override { VANTAGE_REQUIRE_SHARED_DATA(); }
};

TEST_F(SharedWorlds, SmallHouseSupportSurfaceHeights) {
  const World w = loadWorld(test::sharedData() / "env_small_house/worlds/small_house.world");
  EXPECT_EQ(w.objects.size(),
            87u);  // every model instance has geometry (the ceiling is commented out)
  struct Expect {
    const char* name;
    double top_m;
  };
  for (const Expect& e : {Expect{"KitchenTable_01_001", 0.80}, Expect{"ReadingDesk_01_001", 0.74},
                          Expect{"NightStand_01_001", 0.69}, Expect{"NightStand_01_002", 0.69},
                          Expect{"CoffeeTable_01_001", 0.36}, Expect{"BalconyTable_01_001", 0.40},
                          Expect{"TVCabinet_01_001", 0.49}}) {
    const WorldObject* o = find(w, e.name);
    ASSERT_NE(o, nullptr) << e.name;
    EXPECT_NEAR(o->bounds.max.z(), e.top_m, 0.05) << e.name;
  }
  const WorldObject* k = find(w, "KitchenTable_01_001");
  EXPECT_NEAR((k->bounds.min.x() + k->bounds.max.x()) / 2, 6.55, 0.1);
  EXPECT_NEAR((k->bounds.min.y() + k->bounds.max.y()) / 2, 0.95, 0.1);
  EXPECT_EQ(k->cls, "table");
  EXPECT_EQ(find(w, "ReadingDesk_01_001")->cls, "desk");
  const Aabb b = w.bounds();
  EXPECT_NEAR(b.max.x() - b.min.x(), 19.0, 0.2);  // HouseWallB: 19 x 11.4 m
  EXPECT_NEAR(b.max.y() - b.min.y(), 11.4, 0.2);
}

TEST_F(SharedWorlds, CafeTablesAndGroundPlane) {
  const World w = loadWorld(test::sharedData() / "env_cafe/worlds/cafe.world");
  ASSERT_EQ(w.planes.size(), 1u);  // model://ground_plane: Gazebo's built-in plane z = 0
  EXPECT_DOUBLE_EQ(w.planes[0].z_m, 0.0);
  const double xs[5] = {0.5, 2.4, -1.5, 2.4, -1.5}, ys[5] = {-1.6, -5.5, -5.5, -9, -9};
  for (int i = 0; i < 5; ++i) {
    const WorldObject* t = find(w, "table" + std::to_string(i + 1));
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->cls, "table");
    EXPECT_NEAR(t->bounds.max.z(), 0.975, 0.01);
    EXPECT_NEAR((t->bounds.min.x() + t->bounds.max.x()) / 2, xs[i], 0.02);
    EXPECT_NEAR((t->bounds.min.y() + t->bounds.max.y()) / 2, ys[i], 0.02);
  }
  const Aabb b = w.bounds();  // stray vertices of cafe.dae excluded
  EXPECT_NEAR(b.max.x(), 5.09, 0.05);
  EXPECT_NEAR(b.max.z(), 2.87, 0.05);
}

TEST_F(SharedWorlds, UnresolvableModelUriIsAClearError) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "w.world", R"(<?xml version="1.0"?>
<sdf version="1.6"><world name="w">
  <include><uri>model://no_such_model</uri></include>
</world></sdf>)");
  try {
    loadWorld(dir / "w.world");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("w.world:3"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot resolve 'model://no_such_model'"), std::string::npos) << m;
    // The library names the option field (front ends spell it their way; the CLI: --model-path).
    EXPECT_NE(m.find("model_path"), std::string::npos) << m;
    EXPECT_EQ(m.find("--"), std::string::npos) << m;
    EXPECT_EQ(e.options(), std::vector<std::string>{"model_path"});
  }
  test::writeText(dir / "bad.world", "<sdf><world><model name='x'>");
  EXPECT_THROW(loadWorld(dir / "bad.world"), Error);
}

TEST_F(SharedWorlds, NestedPosesAndScaleInSdf) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "w.world", R"(<sdf version="1.6"><world name="w">
  <model name="outer"><pose>1 0 0 0 0 1.5707963267948966</pose>
    <link name="l"><pose>2 0 0 0 0 0</pose>
      <visual name="v"><pose>0 0 0.5 0 0 0</pose>
        <geometry><mesh><uri>)" + (test::sourceDir() / "tests/data/cube.obj").string() +
                                       R"(</uri><scale>0.5 0.5 2</scale></mesh></geometry>
      </visual></link></model>
</world></sdf>)");
  const World w = loadWorld(dir / "w.world");
  ASSERT_EQ(w.objects.size(), 1u);
  const Aabb& b = w.objects[0].bounds;
  // model yaw 90° turns the link's 2 m along x into +y: centre (1, 2), z from 0.5 to 2.5.
  EXPECT_NEAR((b.min.x() + b.max.x()) / 2, 1.0, 1e-5);
  EXPECT_NEAR((b.min.y() + b.max.y()) / 2, 2.0, 1e-5);
  EXPECT_NEAR(b.min.z(), 0.5, 1e-5);
  EXPECT_NEAR(b.max.z(), 2.5, 1e-5);
}

// Mapping the small house: walls where its 2D map has them, table tops at their heights.
TEST_F(SharedWorlds, SmallHouseMapMatchesItsOwn2DMapAndTableHeights) {
  const World w = loadWorld(test::sharedData() / "env_small_house/worlds/small_house.world");
  MapOptions opt;
  const MapResult r = buildMap(w, opt);
  const octomap::OcTree& tree = *r.tree;
  const double res = opt.resolution_m;

  // Table tops: a surface seen from above within one voxel of SOURCES.md's height.
  struct Top {
    const char* name;
    double top_m;
  };
  for (const Top& t : {Top{"KitchenTable_01_001", 0.80}, Top{"ReadingDesk_01_001", 0.74},
                       Top{"CoffeeTable_01_001", 0.36}}) {
    const Aabb& b = find(w, t.name)->bounds;
    const double cx = (b.min.x() + b.max.x()) / 2, cy = (b.min.y() + b.max.y()) / 2;
    EXPECT_NEAR(test::surfaceTopNear(tree, cx - 0.1, cy - 0.1, cx + 0.1, cy + 0.1, t.top_m),
                t.top_m, res + 1e-6)
        << t.name;
  }

  // Occupied columns between 0.05 and 2.0 m (what a 2D laser map can see) in a 2D mask.
  const OccupancyGrid2D pgm =
      readMapServerYaml(test::sharedData() / "env_small_house/maps/map.yaml");
  std::set<std::pair<int, int>> columns;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = it.getSize() / 2;
    if (it.getZ() + half < 0.05 || it.getZ() - half > 2.0) continue;
    for (double x = it.getX() - half + res / 2; x < it.getX() + half; x += res)
      for (double y = it.getY() - half + res / 2; y < it.getY() + half; y += res)
        columns.emplace(static_cast<int>(std::floor(x / res)),
                        static_cast<int>(std::floor(y / res)));
  }
  int64_t occupied = 0, matched = 0;
  const int reach = static_cast<int>(std::ceil(0.1 / res));
  for (int iy = 0; iy < pgm.height; ++iy)
    for (int ix = 0; ix < pgm.width; ++ix) {
      if (pgm.at(ix, iy) != OccupancyGrid2D::Cell::kOccupied) continue;
      ++occupied;
      const double x = pgm.cellCentreX(ix), y = pgm.cellCentreY(iy);
      bool near = false;
      for (int dy = -reach; dy <= reach && !near; ++dy)
        for (int dx = -reach; dx <= reach && !near; ++dx) {
          const int cx = static_cast<int>(std::floor(x / res)) + dx;
          const int cy = static_cast<int>(std::floor(y / res)) + dy;
          if (std::hypot(dx * res, dy * res) <= 0.1 + 1e-9 && columns.count({cx, cy})) near = true;
        }
      matched += near;
    }
  ASSERT_GT(occupied, 1000);
  const double fraction = static_cast<double>(matched) / occupied;
  RecordProperty("pgm_occupied_pixels_matched", std::to_string(fraction));
  std::cout << "small house: " << matched << " of " << occupied
            << " occupied 2D-map pixels lie within 0.1 m of an occupied map column ("
            << 100 * fraction << "%)\n";
  EXPECT_GE(fraction, 0.90);
}

}  // namespace
}  // namespace vantage
