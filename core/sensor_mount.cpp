#include "vantage/core/sensor_mount.h"

#include <cmath>

namespace vantage {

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

}  // namespace vantage
