#pragma once
/// @file bake_options.h
/// Every option of the bake, with its default, in one struct (units in the names), and the
/// visibility backends.

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "vantage/core/sensor_mount.h"
#include "vantage/kernels/camera.h"

namespace vantage {

/// How V is computed (precompute/visibility/, one file each).
enum class Backend {
  kEmbree,       ///< target-centric: one Embree occlusion ray per (position, cell) pair (default)
  kEmbreePixel,  ///< pixel-centric: the frustum's pixel rays, what the sensor does
  kCpuDda,       ///< target-centric: the kernels' 3D DDA over a bit grid, on the CPU
  kCuda,         ///< the same kernels on an NVIDIA GPU (a VANTAGE_WITH_CUDA build)
  kReference,    ///< target-centric with OctoMap's castRay: plain and slow, the oracle
};
/// "embree", "embree-pixel", "cpu-dda", "cuda", "reference". @throws Error for anything else.
Backend parseBackend(const std::string& name);
const char* backendName(Backend b);

struct BakeOptions {
  kernels::PinholeCamera camera;  ///< Kinect v1 defaults
  /// Height of the floor in the map frame; every other height (container bands, the obstacle
  /// band, the camera) is measured from it. NaN: bake() detects it (detectFloorHeight); the
  /// stages called on their own take NaN as 0.
  double floor_height_m = std::numeric_limits<double>::quiet_NaN();
  double camera_height_m = 1.0;  ///< optical centre above the floor
  double camera_pitch_down_deg = 20.0;
  std::vector<double> tilts_deg{0.0};  ///< extra tilt settings added to the pitch (pan/tilt unit)
  int yaws = 8;                        ///< K orientations, yaw_k = 2π k / K
  double viewpoint_stride_m = 0.10;    ///< viewpoint grid spacing, a multiple of the map's r
  double robot_radius_m = 0.20;
  double obstacle_min_height_m = 0.10;  ///< the 2D map's obstacle band above the floor
  double obstacle_max_height_m = 1.80;
  bool unknown_occludes = true;  ///< unknown space blocks the view (else counts as free)
  /// A top face is seen only from at least this far above its plane (angle between the viewing
  /// ray and the surface): depth cameras return nothing at grazing incidence, and a camera level
  /// with a surface sees it edge-on.
  double min_incidence_deg = 5.0;
  Backend backend = Backend::kEmbree;
  /// cpu-dda and cuda: memory one tile may use, MiB (0: 1 GiB on the CPU, 80% of the free GPU
  /// memory); larger maps are baked in tiles.
  double device_memory_mb = 0;
  int pixel_step = 1;  ///< embree-pixel: cast every n-th pixel in u and v
  std::string object;  ///< when set, only its container classes count
  /// The object's weights per container class (semantics.yaml), recorded in the manifest as the
  /// bundle's prior (bakeFiles fills them in from the semantics when object is set).
  std::map<std::string, double> prior_weights;
  /// The robot profile the camera and radius came from (name and SHA-256 of its file), recorded
  /// in the manifest; empty when the options were set one by one.
  std::string robot, robot_sha256;
  /// Where searches start (x, y in metres; the map record's start poses): the coverage ceiling
  /// counts only viewpoints reachable from them. Empty: the largest navigable region.
  std::vector<std::array<double, 2>> start_positions_m;
  double expected_resolution_m = 0.0;  ///< when > 0, the map must have this resolution

  /// @param[out] error what is wrong, naming the field. @return whether every option is in range.
  bool isValid(std::string* error) const;
  int orientations() const { return yaws * static_cast<int>(tilts_deg.size()); }
  double floor() const { return std::isnan(floor_height_m) ? 0.0 : floor_height_m; }
  /// The camera as mounted (floor() as its floor): what the renderer and observe() use.
  CameraMount mount() const {
    return {camera, camera_height_m, camera_pitch_down_deg, tilts_deg, floor()};
  }
};

/// The options as a JSON object, keys = field names (what a bundle's manifest records).
std::string optionsRecord(const BakeOptions& o);

}  // namespace vantage
