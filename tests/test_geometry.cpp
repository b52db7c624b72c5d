// Poses and primitives against hand-computed geometry.
#include <gtest/gtest.h>

#include <map>

#include "vantage/geometry.h"

namespace vantage {
namespace {

TEST(Pose, YawRotatesCounterClockwiseAboutZ) {
  const auto T = poseToTransform({1, 2, 3, 0, 0, M_PI / 2});
  const Eigen::Vector3d p = T * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 3, 1e-12);
  EXPECT_NEAR(p.z(), 3, 1e-12);
}

TEST(Pose, FixedAxisRollPitchYawIsRzRyRx) {
  // The rotation must equal the product of the three elementary matrices, in this order.
  const double r = 0.3, p = -0.7, y = 1.1;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  const auto T = poseToTransform({0, 0, 0, r, p, y});
  EXPECT_TRUE(T.linear().isApprox(Rz * Ry * Rx, 1e-12));
  // Roll alone about x: y axis goes to z.
  const Eigen::Vector3d v = poseToTransform({0, 0, 0, M_PI / 2, 0, 0}) * Eigen::Vector3d(0, 1, 0);
  EXPECT_NEAR(v.z(), 1, 1e-12);
}

TEST(Pose, ParentThenChildComposition) {
  // A part 1 m ahead of its parent, the parent turned 90° at (5, 0): the part lands at (5, 1).
  const Eigen::Isometry3d parent = poseToTransform({5, 0, 0, 0, 0, M_PI / 2});
  const Eigen::Isometry3d child = poseToTransform({1, 0, 0.5, 0, 0, 0});
  const Eigen::Vector3d p = (parent * child).translation();
  EXPECT_NEAR(p.x(), 5, 1e-12);
  EXPECT_NEAR(p.y(), 1, 1e-12);
  EXPECT_NEAR(p.z(), 0.5, 1e-12);
}

TEST(Primitives, BoundsAndClosedSurfaces) {
  const TriangleMesh box = makeBox({2, 1, 0.5});
  EXPECT_EQ(box.triangles.size(), 12u);
  const Aabb b = box.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(-1, -0.5, -0.25)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(1, 0.5, 0.25)));
  const Aabb c = makeCylinder(0.3, 1.0).triangleBounds();
  EXPECT_NEAR(c.max.x(), 0.3, 1e-6);
  EXPECT_NEAR(c.max.z(), 0.5, 1e-6);
  const Aabb s = makeSphere(0.31).triangleBounds();
  EXPECT_NEAR(s.max.z(), 0.31, 1e-6);
  EXPECT_NEAR(s.min.z(), -0.31, 1e-6);
  // Every edge of a closed surface is shared by exactly two triangles.
  for (const TriangleMesh& m : {box, makeCylinder(0.3, 1.0), makeSphere(0.5)}) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const auto& t : m.triangles)
      for (int e = 0; e < 3; ++e) ++edges[std::minmax(t[e], t[(e + 1) % 3])];
    for (const auto& [edge, n] : edges) EXPECT_EQ(n, 2);
  }
}

TEST(Mesh, AppendAppliesScaleThenPoseAndIgnoresStrayVertices) {
  TriangleMesh unit = makeBox({1, 1, 1});
  unit.vertices.push_back({100, 100, 100});  // unreferenced: must not enter the bounds
  TriangleMesh world;
  const Eigen::Affine3d T =
      Eigen::Affine3d(poseToTransform({10, 0, 1, 0, 0, 0})) * Eigen::Scaling(Eigen::Vector3d(2, 4, 1));
  world.append(unit, T);
  const Aabb b = world.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(9, -2, 0.5)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(11, 2, 1.5)));
}

}  // namespace
}  // namespace vantage
