#pragma once
/// @file segment.h
/// Tabletop segmentation (paper §5): the dominant support plane by RANSAC, the points standing
/// on it inside its convex hull (a polygonal prism), and those points split into object clusters.
/// PCL does the plane, the hull and the prism; clusters grow over the image grid of an organized
/// cloud (PCL's Euclidean clustering for an unorganized one).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/point_cloud.h"

namespace vantage {

class Bundle;

struct SegmentOptions {
  /// RANSAC inlier band around the plane (m). The Kinect's axial σ is 2–6 mm at 1–2 m, so 1 cm
  /// keeps a table's points at those distances.
  double plane_threshold_m = 0.01;
  int plane_iterations = 200;
  /// RANSAC runs on every n-th pixel in u and v (the plane is the largest thing in view; 2 keeps
  /// a quarter of the points and loses nothing measurable).
  int plane_stride_px = 2;
  /// The map's up axis in the cloud's frame, when the camera pose is known: the plane must be
  /// within up_tolerance_deg of horizontal. Unset: the largest plane, any orientation.
  std::optional<std::array<double, 3>> up;
  double up_tolerance_deg = 10.0;
  /// The plane's distance from the camera must lie in this range (m): with the pose known, a
  /// container's height below the camera, which keeps RANSAC off the floor when the floor is
  /// the larger plane in view. Planes outside it are set aside and RANSAC runs again (up to 4
  /// planes).
  double min_plane_distance_m = 0.0, max_plane_distance_m = 1e9;
  /// The prism stands on the convex hull of the plane inliers' largest connected piece (the
  /// inliers also hold stripes of walls and chairs at the table's height, which would widen the
  /// hull and let the walls in); false: on the hull of every inlier (PCL's tutorial).
  bool hull_of_largest_piece = true;
  /// The prism's lower bound above the plane (m); 0: the inlier band plus 5 mm. At or below the
  /// band the table's edge and its noisy points leak into the objects and join every cluster.
  double min_height_m = 0.0;
  double max_height_m = 0.5;  ///< tabletop objects are lower than this (m)
  /// Neighbours join a cluster when closer than this at 1 m depth; the bound grows linearly with
  /// depth, as the Kinect's point spacing does (1.9 mm per pixel at 1 m).
  double cluster_tolerance_m = 0.01;
  /// Organized clouds: grow clusters over the image's 8-neighbourhood (fast, and it does not
  /// join objects that only look close in 3D through a gap). false: PCL's Euclidean clustering.
  bool organized = true;
  /// Occlusion cuts an object standing behind another into pieces: clusters whose footprints
  /// on the plane come within merge_gap_m of each other, whose tops agree within
  /// merge_height_m, and which together are no wider than merge_max_width_m, are joined.
  /// 0: never. Chosen on the 8 mOSD learn frames (bench/results/segmentation.md has the
  /// sweep): tuned there, not validated on other data.
  double merge_gap_m = 0.05;
  double merge_height_m = 0.02;
  double merge_max_width_m = 0.3;
  int min_cluster_points = 150;  ///< smaller clusters are noise or slivers of occluded objects
  /// Supports looked for in one frame (organized clouds): after each, its piece of plane and
  /// everything standing on it are set aside and RANSAC looks again (a second table in view,
  /// a shelf board). 1: the largest support only, as the paper does.
  int max_supports = 1;
  int max_cluster_points = 250000;
  /// @param[out] error what is wrong, naming the field. @return whether the options are in range.
  bool isValid(std::string* error) const;
};

struct TabletopSegmentation {
  bool plane_found = false;
  std::array<double, 4> plane{};  ///< n·p + d = 0, unit n pointing to the camera's side
  int64_t plane_inliers = 0;      ///< points of the whole cloud within the band
  int64_t above_plane = 0;        ///< points in the prism
  std::vector<std::vector<int32_t>> clusters;  ///< indices into the input cloud, largest first
                                               ///< (per support, the first support's first)
  std::vector<int32_t> cluster_support;  ///< per cluster: 0 `plane`, k ≥ 1 more_planes[k − 1]
  std::vector<std::array<double, 4>> more_planes;  ///< further supports (max_supports > 1)
  std::vector<int32_t> label;  ///< per input point: 1 + its cluster, 0 in none, -1 the plane
  std::map<std::string, double> seconds;  ///< per stage
  std::string problem;                    ///< why nothing was found ("" when a plane was)
};

/// The options for a frame whose camera pose in the map (T_map_camera) is known and whose
/// support tops lie between the two heights (map z): the plane must be horizontal and at that
/// distance below the camera (±2 cm), which keeps RANSAC off the floor and the walls.
SegmentOptions supportAt(const SegmentOptions& base, const Eigen::Isometry3d& T_map_camera,
                         double lowest_top_z, double highest_top_z);

/// The heights (map z) a bundle's container tops can have, for supportAt: from the lowest cell
/// top less a voxel (cell tops are the true tops rounded up by up to a voxel) to the highest.
/// Empty (nullopt) when the bundle has no container cell.
std::optional<std::array<double, 2>> containerTopRange(const Bundle& b);

/// The mean of the cloud's points at `indices` (a cluster), in the cloud's frame; zero when empty.
Eigen::Vector3d centroidOf(const PointCloud& cloud, const std::vector<int32_t>& indices);

/// Segments `cloud` (in the camera frame or any frame `options.up` is given in).
/// @throws Error when the options are out of range.
TabletopSegmentation segmentTabletop(const PointCloud& cloud, const SegmentOptions& options = {});

}  // namespace vantage
