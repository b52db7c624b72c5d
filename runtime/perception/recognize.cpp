// VFH signatures of clusters and frame accumulation (recognize.h); the model store and its
// FLANN index are in model_store.cpp.
#include "vantage/perception/recognize.h"

#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "vantage/core/error.h"

namespace vantage {

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr downsample(const Cloud::Ptr& in, double voxel_m) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  const auto leaf = static_cast<float>(voxel_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*out);
  return out;
}
}  // namespace

std::vector<float> vfhSignature(const PointCloud& cloud, const std::vector<int32_t>& indices,
                                const DescriptorOptions& o) {
  std::string why;
  if (!o.isValid(&why)) throw Error(why);
  Cloud::Ptr pts(new Cloud);
  pts->reserve(indices.size());
  for (const int32_t i : indices) {
    if (i < 0 || static_cast<size_t>(i) >= cloud.size()) continue;
    const auto& p = cloud.points[static_cast<size_t>(i)];
    if (isFinitePoint(p)) pts->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  }
  if (static_cast<int>(pts->size()) < o.min_points) return {};
  const Cloud::Ptr voxels = downsample(pts, o.voxel_m);
  if (static_cast<int>(voxels->size()) < o.min_points) return {};

  const Eigen::Vector3d eye = cloud.sensor_pose.translation();
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(voxels);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(o.normal_radius_m);
  ne.setViewPoint(static_cast<float>(eye.x()), static_cast<float>(eye.y()),
                  static_cast<float>(eye.z()));
  ne.compute(*normals);
  // A voxel with too few neighbours has a NaN normal; VFH must not see it.
  Cloud::Ptr kept(new Cloud);
  pcl::PointCloud<pcl::Normal>::Ptr kept_normals(new pcl::PointCloud<pcl::Normal>);
  for (size_t i = 0; i < voxels->size(); ++i) {
    const auto& n = (*normals)[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
      continue;
    kept->push_back((*voxels)[i]);
    kept_normals->push_back(n);
  }
  if (static_cast<int>(kept->size()) < o.min_points) return {};

  pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud(kept);
  vfh.setInputNormals(kept_normals);
  vfh.setSearchMethod(tree);
  vfh.setViewPoint(static_cast<float>(eye.x()), static_cast<float>(eye.y()),
                   static_cast<float>(eye.z()));
  vfh.setNormalizeBins(true);
  vfh.setNormalizeDistance(false);
  vfh.setFillSizeComponent(o.size_component);
  pcl::PointCloud<pcl::VFHSignature308> out;
  vfh.compute(out);
  if (out.size() != 1) return {};
  std::vector<float> sig(out[0].histogram, out[0].histogram + kVfhBins);
  for (float& v : sig)
    if (!std::isfinite(v)) return {};
  return sig;
}

PointCloud accumulateFrames(const std::vector<PointCloud>& frames, Accumulation mode,
                            double voxel_m) {
  if (frames.empty()) throw Error("no frames to accumulate");
  if (!(voxel_m > 0 && voxel_m <= 0.1))
    throw Error("accumulation voxel " + std::to_string(voxel_m) + " m must be in (0, 0.1]");
  bool alike = frames.front().organized();
  for (const auto& f : frames)
    alike &= f.width == frames.front().width && f.height == frames.front().height &&
             f.size() == frames.front().size();
  if (mode == Accumulation::kPixelMean && alike) {
    PointCloud out = frames.front();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (size_t i = 0; i < out.size(); ++i) {
      double x = 0, y = 0, z = 0;
      int n = 0;
      for (const auto& f : frames)
        if (isFinitePoint(f.points[i])) {
          x += f.points[i][0];
          y += f.points[i][1];
          z += f.points[i][2];
          ++n;
        }
      out.points[i] = n ? std::array<float, 3>{static_cast<float>(x / n), static_cast<float>(y / n),
                                               static_cast<float>(z / n)}
                        : std::array<float, 3>{nan, nan, nan};
    }
    return out;
  }
  // One centroid per voxel, keyed in 64 bits (PCL's VoxelGrid keys in 32 and gives up on a room
  // at millimetre voxels); sorted by key so the order does not depend on the frames' order.
  struct Sum {
    double x = 0, y = 0, z = 0;
    int n = 0;
  };
  std::unordered_map<int64_t, Sum> voxels;
  const double inv = 1.0 / voxel_m;
  for (const auto& f : frames)
    for (const auto& p : f.points) {
      if (!isFinitePoint(p)) continue;
      const auto q = [&](float c) {
        return std::clamp<int64_t>(static_cast<int64_t>(std::floor(c * inv)), -(1 << 20),
                                   (1 << 20) - 1) +
               (1 << 20);
      };
      Sum& s = voxels[(q(p[0]) << 42) | (q(p[1]) << 21) | q(p[2])];
      s.x += p[0];
      s.y += p[1];
      s.z += p[2];
      ++s.n;
    }
  std::vector<std::pair<int64_t, Sum>> sorted(voxels.begin(), voxels.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  PointCloud out;
  out.sensor_pose = frames.front().sensor_pose;
  out.points.reserve(sorted.size());
  for (const auto& [k, s] : sorted)
    out.points.push_back({static_cast<float>(s.x / s.n), static_cast<float>(s.y / s.n),
                          static_cast<float>(s.z / s.n)});
  out.width = static_cast<int32_t>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace vantage
