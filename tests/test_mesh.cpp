// Mesh loading with Gazebo's conventions, checked against the figures in shared/data/SOURCES.md.
#include <gtest/gtest.h>

#include "test_support.h"
#include "vantage/error.h"
#include "vantage/world.h"

namespace vantage {
namespace {

TEST(Mesh, ObjCubeLoadsExactly) {
  const TriangleMesh& m = loadMeshFile(test::sourceDir() / "tests/data/cube.obj");
  EXPECT_EQ(m.triangles.size(), 12u);  // quads triangulated
  const Aabb b = m.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(-0.5, -0.5, 0)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(0.5, 0.5, 1)));
}

TEST(Mesh, BrokenAndMissingFilesThrow) {
  EXPECT_THROW(loadMeshFile(test::sourceDir() / "tests/data/broken.obj"), Error);
  EXPECT_THROW(loadMeshFile("/nonexistent/mesh.dae"), Error);
}

TEST(Mesh, ColladaInchUnitsAndInstanceNodes) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // cafe_table.dae: inch units and <instance_node>; 0.913 m square top at 0.775 m.
  const Aabb t = loadMeshFile(test::sharedData() / "env_cafe/models/cafe_table/meshes/cafe_table.dae")
                     .triangleBounds();
  EXPECT_NEAR(t.max.z(), 0.775, 0.005);
  EXPECT_NEAR(t.max.x() - t.min.x(), 0.913, 0.01);
  EXPECT_NEAR(t.max.y() - t.min.y(), 0.913, 0.01);
  EXPECT_NEAR(t.min.z(), 0.0, 0.01);  // Z up kept: the up-axis is ignored
}

TEST(Mesh, StrayVerticesDoNotEnterBounds) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // cafe.dae holds two unreferenced vertices at (26.99, 13.28, 11.75) m.
  const Aabb b = loadMeshFile(test::sharedData() / "env_cafe/models/cafe/meshes/cafe.dae").triangleBounds();
  EXPECT_NEAR(b.max.x(), 5.09, 0.02);
  EXPECT_NEAR(b.min.y(), -12.20, 0.02);
  EXPECT_NEAR(b.max.z(), 2.87, 0.02);
}

TEST(Mesh, ColladaMillimetreUnits) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // coke_can.dae: unit 0.001; a 6.7 cm wide, 12.4 cm tall can (its SDF visual pose shifts z).
  const Aabb b = loadMeshFile(test::sharedData() / "objects/gazebo/coke_can/meshes/coke_can.dae")
                     .triangleBounds();
  EXPECT_NEAR(b.max.z() - b.min.z(), 0.124, 0.005);
  EXPECT_NEAR(b.max.x() - b.min.x(), 0.067, 0.005);
}

}  // namespace
}  // namespace vantage
