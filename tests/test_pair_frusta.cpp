// The batched frustum test (densebake/pair_frusta.h) against the per-pair test it replaces,
// kernels::pairFrustum (itself checked against projected pixels in test_camera.cpp and
// test_visibility_kernels.cpp): masks and rays bit for bit, on random targets and on targets
// placed on the frustum's edges (image borders, the depth range, the reach, the incidence limit),
// where a rounding of a different order would flip a bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "vantage/densebake/pair_frusta.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {
namespace {

struct Cameras {
  std::vector<kernels::CameraAxes> axes;
  kernels::PairTest test;
  explicit Cameras(int orientations, double pitch_deg) {
    for (int o = 0; o < orientations; ++o)
      axes.push_back(kernels::cameraAxes(2 * M_PI * o / orientations + 0.1,
                                         (pitch_deg + 7.0 * (o % 3)) * M_PI / 180.0));
    test.axes = axes.data();
    test.orientations = orientations;
    test.sin_incidence = std::sin(20 * M_PI / 180.0);
    test.reach_m = kernels::maxSeeingDistance(test.camera);
  }
};

/// Targets around camera centre c: uniform in a box, and on the edges of orientation o's
/// frustum (pixel borders at −0.5 and width − 0.5, depths at the range's ends) nudged by a few
/// ulps either way.
std::vector<float> targetsAround(const Cameras& s, const double c[3], std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<float> t;
  auto push = [&](double x, double y, double z) {
    t.push_back(static_cast<float>(x));
    t.push_back(static_cast<float>(y));
    t.push_back(static_cast<float>(z));
  };
  for (int i = 0; i < 300; ++i)
    push(c[0] + 10 * u(rng) - 5, c[1] + 10 * u(rng) - 5, c[2] - 1.5 * u(rng) + 0.2);
  const kernels::PinholeCamera& cam = s.test.camera;
  for (int i = 0; i < 700; ++i) {
    const kernels::CameraAxes& a = s.axes[i % s.axes.size()];
    const double borders_u[] = {-0.5, cam.width_px - 0.5, cam.width_px * u(rng)};
    const double borders_v[] = {-0.5, cam.height_px - 0.5, cam.height_px * u(rng)};
    const double depths[] = {cam.min_range_m, cam.max_range_m, 0.5 + 3.5 * u(rng)};
    const double px = borders_u[i % 3], py = borders_v[(i / 3) % 3], z = depths[(i / 9) % 3];
    const double x = (px - cam.cx_px) / cam.fx_px * z, y = (py - cam.cy_px) / cam.fy_px * z;
    double w[3];
    for (int k = 0; k < 3; ++k) w[k] = c[k] + x * a.right[k] + y * a.down[k] + z * a.forward[k];
    // Float targets land within a float ulp of the edge, on either side.
    push(w[0], w[1], w[2]);
    push(std::nextafter(static_cast<float>(w[0]), 1e9f), w[1], w[2]);
    push(w[0], std::nextafter(static_cast<float>(w[1]), -1e9f), w[2]);
  }
  // On the reach sphere and the incidence cone.
  for (int i = 0; i < 200; ++i) {
    const double az = 2 * M_PI * u(rng);
    const double el = i % 2 ? std::asin(s.test.sin_incidence) : 0.6 * u(rng);
    const double r = i % 4 < 2 ? s.test.reach_m : cam.min_range_m + u(rng);
    push(c[0] + r * std::cos(el) * std::cos(az), c[1] + r * std::cos(el) * std::sin(az),
         c[2] - r * std::sin(el));
  }
  push(NAN, c[1], c[2] - 1);  // a NaN target is seen by nobody
  push(c[0], c[1], c[2]);     // at the camera centre
  return t;
}

TEST(PairFrusta, MasksAndRaysArePairFrustumsBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<int> lanes_tested = {0};
  if (frustumLanes() == 4) lanes_tested.push_back(4);
  int64_t seen = 0, tested = 0, edge_bits = 0;
  for (const int orientations : {1, 8, 16, 64}) {
    const Cameras s(orientations, 20);
    for (int trial = 0; trial < 12; ++trial) {
      const double c[3] = {10 * u(rng) - 5, 10 * u(rng) - 5, 0.8 + 0.4 * u(rng)};
      const std::vector<float> targets = targetsAround(s, c, rng);
      const int64_t n = static_cast<int64_t>(targets.size() / 3);
      uint64_t candidates = ~uint64_t{0};
      if (trial % 3 == 1) candidates = rng() | (uint64_t{rng()} << 32);
      if (trial % 3 == 2) candidates = uint64_t{1} << (rng() % orientations);
      std::vector<uint64_t> want(n);
      std::vector<kernels::PairRay> want_ray(n);
      for (int64_t i = 0; i < n; ++i) {
        const double x[3] = {targets[3 * i], targets[3 * i + 1], targets[3 * i + 2]};
        want[i] = kernels::pairFrustum(s.test, c, x, &want_ray[i], candidates);
        seen += want[i] != 0;
      }
      for (const int lanes : lanes_tested)
        // Every length up to a few lanes past a multiple of four, then the whole list.
        for (const int64_t len : {int64_t{0}, int64_t{1}, int64_t{3}, int64_t{5}, int64_t{32}, n}) {
          const int64_t first = len == n ? 0 : static_cast<int64_t>(rng() % (n - len));
          std::vector<uint64_t> got(len, 12345);
          std::vector<kernels::PairRay> ray(len);
          pairFrusta(s.test, c, targets.data() + 3 * first, len, candidates, got.data(), ray.data(),
                     lanes);
          for (int64_t i = 0; i < len; ++i) {
            ++tested;
            ASSERT_EQ(got[i], want[first + i])
                << lanes << " lanes, target " << first + i << ", " << orientations << " yaws";
            if (!got[i]) continue;
            ASSERT_EQ(std::memcmp(&ray[i], &want_ray[first + i], sizeof(kernels::PairRay)), 0)
                << lanes << " lanes, target " << first + i;
          }
        }
      // How many targets sit so close to an edge that one orientation's bit differs between
      // the target and its nudged copies: the edges are being exercised.
      for (int64_t i = 300; i + 2 < 300 + 2100 && i + 2 < n; i += 3)
        edge_bits += want[i] != want[i + 1] || want[i] != want[i + 2];
    }
  }
  EXPECT_GT(seen, tested / 40);
  EXPECT_GT(edge_bits, 100) << "too few targets on the frustum's edges";
}

TEST(PairFrusta, TargetsExactlyOnTheImageSidesAsPairFrustum) {
  // A camera looking along +x, level: right = (0, −1, 0), down = (0, 0, −1), so a target at
  // v = (2.05078125, ∓1.25, −0.90625) from the centre projects exactly onto the image's left
  // border (x = 525 · 1.25 = −(−0.5 − 319.5) · 2.05078125, kept: x ≥ left · z) or its right one
  // (x = 320 · z, not kept: x < right · z); every product is exact in floats and doubles.
  kernels::PairTest test;
  const kernels::CameraAxes axes = kernels::cameraAxes(0.0, 0.0);
  test.axes = &axes;
  test.orientations = 1;
  test.sin_incidence = std::sin(20 * M_PI / 180.0);
  test.reach_m = kernels::maxSeeingDistance(test.camera);
  const double c[3] = {1.0, 2.0, 1.0};
  const float targets[] = {3.05078125f, 3.25f,    0.09375f,   // on the left side: seen
                           3.05078125f, 0.75f,    0.09375f,   // on the right side: not seen
                           3.05078125f, 0.75001f, 0.09375f};  // just inside the right side
  const uint64_t want[] = {1, 0, 1};
  std::vector<int> lanes_tested = {0};
  if (frustumLanes() == 4) lanes_tested.push_back(4);
  for (const int lanes : lanes_tested) {
    uint64_t got[3];
    kernels::PairRay rays[3];
    pairFrusta(test, c, targets, 3, ~uint64_t{0}, got, rays, lanes);
    for (int i = 0; i < 3; ++i) {
      const double x[3] = {targets[3 * i], targets[3 * i + 1], targets[3 * i + 2]};
      kernels::PairRay ray;
      EXPECT_EQ(kernels::pairFrustum(test, c, x, &ray), want[i]) << "target " << i;
      EXPECT_EQ(got[i], want[i]) << lanes << " lanes, target " << i;
    }
  }
}

TEST(PairFrusta, RefusesLaneCountsThisCpuCannotRun) {
  const Cameras s(8, 20);
  const double c[3] = {0, 0, 1};
  const float t[3] = {1, 0, 0.5f};
  uint64_t mask = 0;
  kernels::PairRay ray;
  EXPECT_THROW(pairFrusta(s.test, c, t, 1, ~uint64_t{0}, &mask, &ray, 8), std::invalid_argument);
  EXPECT_NO_THROW(pairFrusta(s.test, c, t, 1, ~uint64_t{0}, &mask, &ray, 0));
  EXPECT_TRUE(frustumLanes() == 0 || frustumLanes() == 4);
}

}  // namespace
}  // namespace vantage::densebake
