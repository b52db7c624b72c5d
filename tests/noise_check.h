#pragma once
// The depth-noise check shared by the tests and bench_sensor: a camera facing a flat wall, the
// axial σ measured by a plane fit, and the spacing of quantised depths. Independent of the
// renderer's internals: it sees only the frames.
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "vantage/precompute/depth_camera.h"

namespace vantage::test {

/// A camera at the origin looking along +x (level), seeing a wall whose front face is the plane
/// through (d, 0, 0) turned by `angle_deg` about z (0: facing the camera).
struct WallScene {
  World world;
  CameraMount mount;
  WallScene(double d, double angle_deg) {
    const double a = angle_deg * M_PI / 180.0;
    const Eigen::Affine3d T = Eigen::Translation3d(d, 0, 0) *
                              Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                              Eigen::Translation3d(0.05, 0, 0);
    world.addObject("wall", "wall", makeBox({0.1, 40, 40}), T);
    mount.height_m = 0;
    mount.pitch_down_deg = 0;
    mount.camera.min_range_m = 0.3;  // the check spans 0.5 to 4 m with noise on both sides
    mount.camera.max_range_m = 6.0;
  }
  Eigen::Isometry3d pose() const { return mount.cameraInMap(Pose2{0, 0, 0}); }
};

/// σ of the depth residuals in the central 64 × 64 pixels: 1/z of a plane is linear in (u, v),
/// so the plane is fitted to the noisy 1/z by least squares and the residual taken along each
/// pixel's ray (independent of the lateral noise). Returns {measured, expected}: expected is the
/// RMS of the formula over the same pixels' true depth and incidence.
inline std::array<double, 2> measuredSigma(NoiseModel model, double d, double angle_deg) {
  WallScene s(d, angle_deg);
  RenderOptions o;
  o.noise.model = model;
  o.noise.seed = 7;
  const DepthRenderer r(s.world);
  const RenderedFrame exact = r.render(s.mount.camera, s.pose(), {});
  const RenderedFrame f = r.render(s.mount.camera, s.pose(), o);
  Eigen::MatrixXd A(64 * 64, 3);
  Eigen::VectorXd b(64 * 64), z(64 * 64);
  double expected2 = 0;
  int n = 0;
  const Eigen::Matrix3d R = s.pose().linear();
  for (int v = 208; v < 272; ++v)
    for (int u = 288; u < 352; ++u, ++n) {
      const size_t i = static_cast<size_t>(v) * 640 + u;
      A.row(n) << 1.0, u, v;
      b[n] = 1.0 / f.cloud.points[i][2];
      z[n] = f.cloud.points[i][2];
      // The true incidence: the ray against the wall's normal (map frame).
      const Eigen::Vector3d ray =
          (R * Eigen::Vector3d((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0)).normalized();
      const double a = angle_deg * M_PI / 180.0;
      const Eigen::Vector3d normal(std::cos(a), std::sin(a), 0.0);
      const double theta = std::acos(std::abs(ray.dot(normal)));
      const double sz = axialSigmaM(model, exact.cloud.points[i][2], theta);
      expected2 += sz * sz;
    }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  double sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double pred = 1.0 / A.row(k).dot(c);
    sum2 += (z[k] - pred) * (z[k] - pred);
  }
  return {std::sqrt(sum2 / (n - 3)), std::sqrt(expected2 / n)};
}

/// The quantisation step at d, measured: a wall at d m turned 20° (so that neighbouring pixels
/// differ by less than one step and no level is skipped) with noise off and quantisation on; the
/// two distinct depths along the middle row that bracket d are adjacent levels of the lattice.
/// Returns {their spacing, the formula z²·s/(b·f) at their midpoint}.
inline std::array<double, 2> measuredDepthStep(double d) {
  WallScene s(d, 20.0);
  RenderOptions o;
  o.noise.quantization.enabled = true;
  const RenderedFrame f = DepthRenderer(s.world).render(s.mount.camera, s.pose(), o);
  std::set<double> levels;
  for (int u = 0; u < f.cloud.width; ++u) {
    const float z = f.cloud.points[static_cast<size_t>(f.cloud.height / 2) * f.cloud.width + u][2];
    if (std::isfinite(z)) levels.insert(z);
  }
  const auto above = levels.upper_bound(d);
  if (above == levels.begin() || above == levels.end()) return {NAN, NAN};
  const double hi = *above, lo = *std::prev(above);
  return {hi - lo, o.noise.quantization.depthStepM((hi + lo) / 2)};
}

}  // namespace vantage::test
