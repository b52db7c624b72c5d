// Poses against hand-computed geometry.
#include <gtest/gtest.h>

#include "vantage/core/geometry.h"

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

}  // namespace
}  // namespace vantage
