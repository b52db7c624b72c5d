#pragma once
/// @file recognize_in_map.h
/// Recognition where the robot needs it: a cloud taken at a known camera pose in a bundle's map,
/// its support looked for at the heights of the bundle's container tops, its clusters classified
/// by a model store and placed in the map frame. `vantage recognize --pose`, the find simulator
/// and the ROS node all call recognizeInMap().

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"

namespace vantage {

class Bundle;

struct MapRecognitionOptions {
  SegmentOptions segment;  ///< the support is narrowed to the bundle's container tops (supportAt)
  int k = 0;               ///< K of the vote (≤ 0: the store's)
  double unknown_distance = -1;  ///< < 0: the store's
};

/// What one cloud showed: the segmentation, and per cluster what the store took it for (when a
/// store was given) and its centroid in the map frame.
struct MapRecognition {
  TabletopSegmentation segmentation;
  std::vector<RecognizedCluster> clusters;     ///< empty without a store, or without a support
  std::vector<Eigen::Vector3d> centroids;      ///< per cluster of the segmentation, cloud frame
  std::vector<Eigen::Vector3d> centroids_map;  ///< the same in the map frame
  std::map<std::string, double> seconds;       ///< "describe", "match" (classifyClusters)
  /// The first cluster (largest first) taken for class `label`, not unknown; −1 when none.
  int firstOf(int32_t label) const;
};

/// The support options a camera at T_map_camera over bundle `b` gives: the support horizontal,
/// at a container top's height below the camera (the options unchanged for a bundle without
/// container cells).
SegmentOptions supportInMap(const SegmentOptions& base, const Eigen::Isometry3d& T_map_camera,
                            const Bundle& b);

/// Segments `cloud` (in the camera frame, T_map_camera its pose in the map; identity and no
/// bundle: the cloud's own frame, the support anywhere), classifies the clusters with `store`
/// when given, and gives their centroids in the map frame.
/// @throws Error as segmentTabletop and classifyClusters for options out of range.
MapRecognition recognizeInMap(const PointCloud& cloud, const Eigen::Isometry3d& T_map_camera,
                              const Bundle* b, const ModelStore* store,
                              const MapRecognitionOptions& o = {});

}  // namespace vantage
