#include "vantage/core/geometry.h"

#include <cmath>

namespace vantage {

Eigen::Isometry3d poseToTransform(const Pose6& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
  T.linear() = (Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

bool insidePolygon(const std::vector<std::array<double, 2>>& poly, double x, double y) {
  bool in = false;
  for (size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++)
    if ((poly[a][1] > y) != (poly[b][1] > y) &&
        x < (poly[b][0] - poly[a][0]) * (y - poly[a][1]) / (poly[b][1] - poly[a][1]) + poly[a][0])
      in = !in;
  return in;
}

}  // namespace vantage
