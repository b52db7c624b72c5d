#pragma once
/// @file depth_camera.h
/// The depth camera as a simulation: Embree against the world's triangles (never the voxel map:
/// the map is what the sensor is compared with), per-pixel rays through the bake's pinhole model,
/// the depth range, no return at grazing incidence, and a published Kinect v1 noise model with
/// the sensor's disparity quantisation, seeded so that frames are reproducible.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/core/point_cloud.h"
#include "vantage/core/sensor_mount.h"
#include "vantage/precompute/world.h"

namespace vantage {

/// Axial (and lateral) depth noise, by name.
enum class NoiseModel {
  kNone,            ///< exact depths
  kNguyen2012,      ///< Nguyen, Izadi, Lovell, 3DIMPVT 2012 (axial and lateral, angle-dependent)
  kKhoshelham2012,  ///< Khoshelham & Oude Elberink, Sensors 12:1437, 2012 (axial, ∝ z²)
};
/// "none", "nguyen2012", "khoshelham2012". @throws Error naming the models for anything else.
NoiseModel parseNoiseModel(const std::string& name);
const char* noiseModelName(NoiseModel m);

/// Axial standard deviation σ_z (m) at depth z (m) and incidence θ (rad, between the ray and the
/// surface normal).
/// - nguyen2012: σ_z = 0.0012 + 0.0019·(z − 0.4)² for θ ≤ 60°; beyond, plus
///   0.0001·θ² / (√z·(π/2 − θ)²).
/// - khoshelham2012: σ_z = 1.425·10⁻³·z² (independent of θ).
/// - none: 0.
double axialSigmaM(NoiseModel m, double z_m, double theta_rad);
/// Lateral standard deviation in pixels (nguyen2012: 0.8 + 0.035·θ/(π/2 − θ); others 0); in
/// metres it is σ_L · z / f_x.
double lateralSigmaPx(NoiseModel m, double theta_rad);

/// How a Kinect v1 turns disparity into depth: z = b·f / d with d in 1/8-pixel steps.
struct DisparityQuantization {
  bool enabled = false;
  double baseline_m = 0.075;   ///< IR projector to IR camera
  double focal_ir_px = 580.0;  ///< the IR camera's focal length
  double step_px = 0.125;      ///< the disparity step (1/8 pixel)
  /// The depth of the disparity step nearest to z's disparity.
  double quantize(double z_m) const;
  /// The spacing of representable depths at z: z² · step / (b·f) (to first order).
  double depthStepM(double z_m) const;
};

/// A seed for item k of a run seeded with `seed` (SplitMix64's finaliser of the pair): streams
/// for different k are unrelated, and item k's does not depend on which items ran before it.
uint64_t mixSeed(uint64_t seed, uint64_t k);

struct DepthNoise {
  NoiseModel model = NoiseModel::kNone;
  DisparityQuantization quantization;
  uint64_t seed = 1;  ///< the same seed, pose and world give the same frame, bit for bit
};

struct RenderOptions {
  /// No return where the ray meets the surface more than this far from its normal (depth
  /// cameras see nothing at grazing incidence). 85° matches the bake's min_incidence_deg of 5°.
  double max_incidence_deg = 85.0;
  DepthNoise noise;
};

/// One rendered frame: the organized cloud in the camera optical frame (x right, y down,
/// z forward; NaN where there is no return, as a Kinect driver writes it), and per pixel the
/// world object whose surface it saw (-1: none), the ground truth for segmentation.
struct RenderedFrame {
  PointCloud cloud;
  std::vector<int32_t> object_of_pixel;
  int64_t rays = 0;          ///< pixel rays cast
  int64_t returns = 0;       ///< pixels with a depth
  int64_t grazing = 0;       ///< hits dropped for incidence beyond max_incidence_deg
  int64_t out_of_range = 0;  ///< hits (after noise) outside the depth range
};

/// An Embree scene of a world's triangles that renders depth frames; safe to share between
/// threads once built.
class DepthRenderer {
 public:
  /// @throws Error when the world has no triangles.
  explicit DepthRenderer(const World& world);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Renders the camera of `mount` at T_map_camera (optical frame in the map frame). Uses every
  /// core (TBB); the noise is seeded per tile, so the frame does not depend on the thread count.
  RenderedFrame render(const kernels::PinholeCamera& camera, const Eigen::Isometry3d& T_map_camera,
                       const RenderOptions& options) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The cloud in the map frame: points transformed by T_map_camera, VIEWPOINT set to it (PCL's
/// convention for registered clouds); NaN points stay NaN so the cloud stays organized.
PointCloud toMapFrame(const PointCloud& camera_frame, const Eigen::Isometry3d& T_map_camera);

}  // namespace vantage
