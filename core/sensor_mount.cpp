#include "vantage/core/sensor_mount.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vantage {

nlohmann::json cameraJson(const kernels::PinholeCamera& c) {
  return {{"width_px", c.width_px},
          {"height_px", c.height_px},
          {"fx_px", c.fx_px},
          {"fy_px", c.fy_px},
          {"cx_px", c.cx_px},
          {"cy_px", c.cy_px},
          {"min_range_m", c.min_range_m},
          {"max_range_m", c.max_range_m}};
}

Eigen::Isometry3d CameraMount::cameraInMap(const Pose2& robot, double tilt_deg) const {
  const kernels::CameraAxes a =
      kernels::cameraAxes(robot.yaw_rad, (pitch_down_deg + tilt_deg) * M_PI / 180.0);
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(a.right[0], a.right[1], a.right[2]);
  r.col(1) = Eigen::Vector3d(a.down[0], a.down[1], a.down[2]);
  r.col(2) = Eigen::Vector3d(a.forward[0], a.forward[1], a.forward[2]);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(robot.x_m, robot.y_m, floor_height_m + height_m);
  return t;
}

std::string cameraProblem(const kernels::PinholeCamera& c) {
  std::ostringstream e;
  if (!(c.width_px > 0 && c.height_px > 0 && c.width_px <= 16384 && c.height_px <= 16384))
    e << "camera width_px and height_px must be 1 to 16384 (a zero field of view sees nothing)";
  else if (!(c.fx_px > 0 && c.fy_px > 0 && c.fx_px < 1e6 && c.fy_px < 1e6))
    e << "camera fx_px and fy_px must be in (0, 1e6) px";
  else if (!(std::isfinite(c.cx_px) && std::isfinite(c.cy_px)))
    e << "camera cx_px and cy_px must be finite";
  else if (!(c.min_range_m >= 0 && c.min_range_m < c.max_range_m && c.max_range_m < 1000))
    e << "camera min_range_m (" << c.min_range_m << ") must be >= 0 and below max_range_m ("
      << c.max_range_m << "), which must be below 1000 m";
  return e.str();
}

std::string tiltsProblem(const std::vector<double>& tilts_deg, double camera_pitch_down_deg) {
  if (tilts_deg.empty()) return "tilts_deg needs at least one value (0 for none)";
  if (std::any_of(tilts_deg.begin(), tilts_deg.end(),
                  [&](double t) { return !(std::abs(camera_pitch_down_deg + t) < 90); }))
    return "every tilt must be a number that keeps the pitch (camera_pitch_down_deg + tilt) "
           "within (-90, 90) degrees";
  return "";
}

std::string mountProblem(double robot_radius_m, double camera_height_m,
                         double camera_pitch_down_deg) {
  if (!(robot_radius_m >= 0 && robot_radius_m < 2)) return "robot_radius_m must be in [0, 2) m";
  if (!(camera_height_m > 0 && camera_height_m < 3)) return "camera_height_m must be in (0, 3) m";
  if (!(std::abs(camera_pitch_down_deg) < 90)) return "camera_pitch_down_deg must be in (-90, 90)";
  return "";
}

}  // namespace vantage
