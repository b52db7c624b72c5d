// SegmentOptions' and DescriptorOptions' ranges (segment.h, recognize.h); built with or without
// PCL.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"
#include "vantage/runtime/bundle.h"

namespace vantage {

bool DescriptorOptions::isValid(std::string* error) const {
  std::ostringstream e;
  if (!(voxel_m > 0 && voxel_m <= 0.1))
    e << "descriptor voxel " << voxel_m << " m must be in (0, 0.1]";
  else if (!(normal_radius_m >= voxel_m && normal_radius_m <= 0.2))
    e << "normal radius " << normal_radius_m << " m must be in [voxel, 0.2]";
  else if (min_points < 3)
    e << "descriptor min_points " << min_points << " must be at least 3";
  if (e.str().empty()) return true;
  if (error) *error = e.str();
  return false;
}

bool SegmentOptions::isValid(std::string* error) const {
  std::ostringstream e;
  if (!(plane_threshold_m > 0 && plane_threshold_m < 0.2))
    e << "plane_threshold_m must be in (0, 0.2) m";
  else if (plane_iterations < 1 || plane_iterations > 100000)
    e << "plane_iterations must be 1 to 100000";
  else if (plane_stride_px < 1 || plane_stride_px > 64)
    e << "plane_stride_px must be 1 to 64";
  else if (!(min_plane_distance_m >= 0 && min_plane_distance_m < max_plane_distance_m))
    e << "min_plane_distance_m must be >= 0 and below max_plane_distance_m";
  else if (!(up_tolerance_deg > 0 && up_tolerance_deg < 90))
    e << "up_tolerance_deg must be in (0, 90)";
  else if (!(min_height_m >= 0 && min_height_m < max_height_m && max_height_m < 5))
    e << "min_height_m and max_height_m must satisfy 0 <= min < max < 5 m";
  else if (!(cluster_tolerance_m > 0 && cluster_tolerance_m < 1))
    e << "cluster_tolerance_m must be in (0, 1) m";
  else if (min_cluster_points < 1 || max_cluster_points < min_cluster_points)
    e << "min_cluster_points must be >= 1 and <= max_cluster_points";
  else if (max_supports < 1 || max_supports > 16)
    e << "max_supports must be 1 to 16";
  else if (up && !(std::isfinite((*up)[0]) && std::isfinite((*up)[1]) && std::isfinite((*up)[2]) &&
                   std::hypot((*up)[0], (*up)[1], (*up)[2]) > 1e-6))
    e << "up must be a finite, non-zero vector";
  if (error) *error = e.str();
  return e.str().empty();
}

SegmentOptions supportAt(const SegmentOptions& base, const Eigen::Isometry3d& T,
                         double lowest_top_z, double highest_top_z) {
  SegmentOptions so = base;
  const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  so.up = std::array<double, 3>{up.x(), up.y(), up.z()};
  so.min_plane_distance_m = std::max(0.0, T.translation().z() - highest_top_z - 0.02);
  so.max_plane_distance_m =
      std::max(so.min_plane_distance_m + 0.04, T.translation().z() - lowest_top_z + 0.02);
  return so;
}

std::optional<std::array<double, 2>> containerTopRange(const Bundle& b) {
  if (b.cells() == 0) return std::nullopt;
  const float* t = b.targets.as<float>();
  double lo = 1e300, hi = -1e300;
  for (int64_t c = 0; c < b.cells(); ++c) {
    lo = std::min(lo, static_cast<double>(t[4 * c + 2]));
    hi = std::max(hi, static_cast<double>(t[4 * c + 2]));
  }
  return std::array<double, 2>{lo - b.resolution_m, hi};
}

Eigen::Vector3d centroidOf(const PointCloud& cloud, const std::vector<int32_t>& indices) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const int32_t i : indices) {
    const auto& q = cloud.points[static_cast<size_t>(i)];
    c += Eigen::Vector3d(q[0], q[1], q[2]);
  }
  return indices.empty() ? c : Eigen::Vector3d(c / static_cast<double>(indices.size()));
}

}  // namespace vantage
