// The bake's options: validation, the backends' names, and the record a bundle keeps.
#include "vantage/precompute/bake_options.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

namespace {
constexpr std::pair<Backend, const char*> kBackends[] = {{Backend::kEmbree, "embree"},
                                                         {Backend::kEmbreePixel, "embree-pixel"},
                                                         {Backend::kCpuDda, "cpu-dda"},
                                                         {Backend::kCuda, "cuda"},
                                                         {Backend::kReference, "reference"}};
}  // namespace

Backend parseBackend(const std::string& name) {
  for (const auto& [b, n] : kBackends)
    if (name == n) return b;
  throw Error("unknown backend '" + name +
              "' (use embree, embree-pixel, cpu-dda, cuda or reference)");
}

const char* backendName(Backend b) {
  for (const auto& [k, n] : kBackends)
    if (k == b) return n;
  return "?";
}

bool BakeOptions::isValid(std::string* error) const {
  std::ostringstream e;
  // The camera, the tilts and the mount are checked as a robot profile's are (sensor_mount.h).
  std::string p;
  if (!(p = cameraProblem(camera)).empty())
    e << p;
  else if (!(yaws >= 1 && orientations() <= 64))
    e << "yaws must be >= 1 (and yaws × tilts <= 64), got " << yaws;
  else if (!(p = tiltsProblem(tilts_deg, camera_pitch_down_deg)).empty())
    e << p;
  else if (!(viewpoint_stride_m > 0 && viewpoint_stride_m <= 100))
    e << "viewpoint_stride_m must be in (0, 100] m";
  else if (!(p = mountProblem(robot_radius_m, camera_height_m, camera_pitch_down_deg)).empty())
    e << p;
  else if (!(obstacle_min_height_m < obstacle_max_height_m))
    e << "obstacle_min_height_m must be below obstacle_max_height_m";
  else if (!(device_memory_mb >= 0))
    e << "device_memory_mb must be >= 0 (0: automatic)";
  else if (!(min_incidence_deg >= 0 && min_incidence_deg < 90))
    e << "min_incidence_deg must be in [0, 90)";
  else if (!(pixel_step >= 1))
    e << "pixel_step must be >= 1";
  if (error) *error = e.str();
  return e.str().empty();
}

std::string optionsRecord(const BakeOptions& o) {
  const auto& c = o.camera;
  const nlohmann::json j = {
      {"camera", cameraJson(c)},
      {"camera_height_m", o.camera_height_m},
      {"floor_height_m",
       std::isnan(o.floor_height_m) ? nlohmann::json("auto") : nlohmann::json(o.floor_height_m)},
      {"camera_pitch_down_deg", o.camera_pitch_down_deg},
      {"tilts_deg", o.tilts_deg},
      {"yaws", o.yaws},
      {"viewpoint_stride_m", o.viewpoint_stride_m},
      {"robot_radius_m", o.robot_radius_m},
      {"obstacle_min_height_m", o.obstacle_min_height_m},
      {"obstacle_max_height_m", o.obstacle_max_height_m},
      {"unknown_occludes", o.unknown_occludes},
      {"min_incidence_deg", o.min_incidence_deg},
      {"backend", backendName(o.backend)},
      {"pixel_step", o.pixel_step},
      {"device_memory_mb", o.device_memory_mb},
      {"object", o.object},
      {"prior_weights", o.prior_weights},
      {"robot", o.robot},
      {"robot_sha256", o.robot_sha256},
      {"start_positions_m", o.start_positions_m},
      {"expected_resolution_m", o.expected_resolution_m}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace vantage
