#include "vantage/perception/recognize_in_map.h"

#include "vantage/runtime/bundle.h"

namespace vantage {

int MapRecognition::firstOf(int32_t label) const {
  for (size_t i = 0; i < clusters.size(); ++i)
    if (!clusters[i].classification.unknown && clusters[i].classification.label == label)
      return static_cast<int>(i);
  return -1;
}

SegmentOptions supportInMap(const SegmentOptions& base, const Eigen::Isometry3d& T_map_camera,
                            const Bundle& b) {
  const auto tops = containerTopRange(b);
  return tops ? supportAt(base, T_map_camera, (*tops)[0], (*tops)[1]) : base;
}

MapRecognition recognizeInMap(const PointCloud& cloud, const Eigen::Isometry3d& T_map_camera,
                              const Bundle* b, const ModelStore* store,
                              const MapRecognitionOptions& o) {
  MapRecognition r;
  const SegmentOptions so = b ? supportInMap(o.segment, T_map_camera, *b) : o.segment;
  r.segmentation = segmentTabletop(cloud, so);
  if (!r.segmentation.plane_found) return r;
  if (store) {
    r.seconds = {{"describe", 0.0}, {"match", 0.0}};
    r.clusters =
        classifyClusters(cloud, r.segmentation, *store, o.k, o.unknown_distance, &r.seconds);
  }
  for (size_t i = 0; i < r.segmentation.clusters.size(); ++i) {
    r.centroids.push_back(r.clusters.empty() ? centroidOf(cloud, r.segmentation.clusters[i])
                                             : r.clusters[i].centroid);
    r.centroids_map.push_back(T_map_camera * r.centroids.back());
  }
  return r;
}

}  // namespace vantage
