// The camera model against hand-computed pinhole geometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "vantage/kernels/camera.h"

namespace vantage::kernels {
namespace {

TEST(Camera, AxesAreOrthonormalAndRightHanded) {
  for (double yaw : {0.0, 0.7, -2.0})
    for (double pitch : {0.0, 0.35, -0.2}) {
      const CameraAxes a = cameraAxes(yaw, pitch);
      const Eigen::Vector3d r(a.right), d(a.down), f(a.forward);
      EXPECT_NEAR(r.norm(), 1, 1e-12);
      EXPECT_NEAR(d.norm(), 1, 1e-12);
      EXPECT_NEAR(f.norm(), 1, 1e-12);
      EXPECT_NEAR(r.dot(f), 0, 1e-12);
      EXPECT_NEAR(d.dot(f), 0, 1e-12);
      EXPECT_TRUE(r.cross(d).isApprox(f, 1e-12));  // optical frame: x right, y down, z forward
      EXPECT_LE(d.z(), 0.0);                       // "down" never points up for |pitch| < 90°
    }
}

TEST(Camera, ProjectsLikeAPinhole) {
  const PinholeCamera cam;
  const CameraAxes a = cameraAxes(0.0, 0.0);  // looking along +x, level
  double u, v, z;
  const double ahead[3] = {2.0, 0.0, 0.0};
  ASSERT_TRUE(project(cam, a, ahead, &u, &v, &z));
  EXPECT_DOUBLE_EQ(u, 319.5);
  EXPECT_DOUBLE_EQ(v, 239.5);
  EXPECT_DOUBLE_EQ(z, 2.0);
  // 0.5 m to the left (+y) at 2 m: u = cx - fx * 0.25; 0.2 m up: v = cy - fy * 0.1.
  const double p[3] = {2.0, 0.5, 0.2};
  ASSERT_TRUE(project(cam, a, p, &u, &v, &z));
  EXPECT_NEAR(u, 319.5 - 525 * 0.25, 1e-9);
  EXPECT_NEAR(v, 239.5 - 525 * 0.1, 1e-9);
  const double behind[3] = {-1.0, 0.0, 0.0};
  EXPECT_FALSE(project(cam, a, behind, &u, &v, &z));
}

TEST(Camera, FrustumEdgesAndRange) {
  const PinholeCamera cam;
  const CameraAxes a = cameraAxes(0.0, 0.0);
  const double half_h = std::atan(320.0 / 525.0);  // to the outer pixel edge
  for (double depth : {0.6, 2.0, 3.9}) {
    const double in[3] = {depth, depth * std::tan(half_h) * 0.999, 0};
    const double out[3] = {depth, depth * std::tan(half_h) * 1.001, 0};
    EXPECT_TRUE(inFrustum(cam, a, in)) << depth;
    EXPECT_FALSE(inFrustum(cam, a, out)) << depth;
  }
  const double near[3] = {0.45, 0, 0}, far[3] = {4.05, 0, 0};
  EXPECT_FALSE(inFrustum(cam, a, near));
  EXPECT_FALSE(inFrustum(cam, a, far));
  // Pitched 20° down, a point on the floor 1 m below and 2.75 m ahead lies near the centre row:
  // its depression is atan(1/2.75) = 20.0°.
  const CameraAxes p = cameraAxes(0.0, 20.0 * M_PI / 180.0);
  double u, v, z;
  const double floor_pt[3] = {2.7474774, 0.0, -1.0};
  ASSERT_TRUE(project(cam, p, floor_pt, &u, &v, &z));
  EXPECT_NEAR(v, 239.5, 0.05);
  EXPECT_NEAR(z, std::hypot(2.7474774, 1.0), 1e-6);
}

TEST(Camera, PixelRaysProjectBackToTheirPixel) {
  const PinholeCamera cam;
  const CameraAxes a = cameraAxes(1.1, 0.3);
  for (double u : {0.0, 100.5, 319.5, 639.0})
    for (double v : {0.0, 239.5, 479.0}) {
      double d[3];
      pixelRay(cam, a, u, v, d);
      double pu, pv, z;
      ASSERT_TRUE(project(cam, a, d, &pu, &pv, &z));
      EXPECT_NEAR(pu, u, 1e-9);
      EXPECT_NEAR(pv, v, 1e-9);
    }
  // The far corner of the frustum is the farthest visible point.
  const double corner = maxSeeingDistance(cam);
  EXPECT_NEAR(corner, 4.0 * std::sqrt(1 + std::pow(320 / 525.0, 2) + std::pow(240 / 525.0, 2)),
              1e-9);
}

}  // namespace
}  // namespace vantage::kernels
