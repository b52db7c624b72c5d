#pragma once
// Training and testing of the recognition (paper §5.1–5.2): views of catalogue objects standing
// on a table, rendered with the depth camera and its noise model, segmented by the same pipeline
// the robot runs, described by VFH; and test scenes (unseen poses, distances, seeds, distractors,
// partial occlusion) scored for precision and recall per class against K.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/scene_objects.h"

namespace vantage::training {

struct TrainOptions {
  /// Camera distances from the object (m, horizontal): the paper trains beyond 0.6 m; out to
  /// 3.4 m because the searches' views see objects that far (the camera's range is 4 m), and a
  /// store trained to 1.9 m missed half the objects in view there (README, recognition).
  std::vector<double> distances_m{0.7, 1.0, 1.4, 1.9, 2.6, 3.4};
  /// Camera heights above the floor (m): a TurtleBot's Kinect (~0.9 m) to a mast (~1.5 m).
  std::vector<double> camera_heights_m{0.9, 1.2, 1.5};
  int azimuths = 24;  ///< views around the object (every 15° by default)
  double table_height_m = 0.75;
  double table_length_m = 1.2, table_width_m = 0.8;
  RenderOptions render;  ///< noise model and seed (nguyen2012 by default, see trainDefaults)
  kernels::PinholeCamera camera;
  SegmentOptions segment;
  DescriptorOptions descriptor;
  double min_iou = 0.5;  ///< a cluster stands for an object when IoU ≥ this (as in the tests)
};
/// The defaults `vantage train` uses (Kinect noise on).
TrainOptions trainDefaults();

/// A world with a floor and one table, top at table_height_m, centred on the origin.
World tableWorld(const TrainOptions& o);

/// T_map_camera of a camera at `eye` looking at `target` (optical frame: x right, y down).
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// A cluster matched to the world object whose pixels it covers with the best IoU.
struct ClusterMatch {
  int32_t object = -1;  ///< index into World::objects (-1: none reaches min_iou)
  double iou = 0;
  int32_t nearest_object = -1;  ///< the best IoU's object, even below min_iou (-1: no overlap)
  double nearest_iou = 0;
};
/// The truth segmentation can reach: object_of_pixel with every pixel at or below the prism's
/// lower bound over the support (top at support_z, map frame) set to -1. A bowl's inside floor
/// or a can's bottom rim lies in the table's band, where no cluster can have it.
std::vector<int32_t> standingPixels(const PointCloud& cloud,
                                    const std::vector<int32_t>& object_of_pixel,
                                    const Eigen::Isometry3d& T_map_camera, double support_z,
                                    const SegmentOptions& options);

/// For each cluster, the world object among `candidates` it stands for (by pixel IoU).
std::vector<ClusterMatch> matchClusters(const TabletopSegmentation& s,
                                        const std::vector<int32_t>& object_of_pixel,
                                        const std::vector<size_t>& candidates, double min_iou);

struct TrainingSet {
  ModelStoreData data;
  std::vector<ModelObject> objects;
  std::vector<std::string> classes;
  int64_t views = 0, failed = 0;      ///< views rendered; views that gave no matching cluster
  std::vector<std::string> failures;  ///< a few examples of why
};
/// Renders every object of `objects` from the view sphere and keeps one signature per view.
/// `progress(done, total)` is called now and then.
TrainingSet renderTrainingSet(const std::vector<CatalogObject>& objects, const TrainOptions& o,
                              const std::function<void(int64_t, int64_t)>& progress = {});

/// One test cluster: its true class (-1: no object, e.g. a fragment), and its neighbours.
struct TestSample {
  int32_t truth = -1;
  std::vector<Neighbour> neighbours;  ///< up to kMaxK, nearest first
  int mode = 0;  ///< 0: one frame; frames merged at one pose: 1 per-pixel mean, 2 voxels
  int32_t points = 0;
  double iou = 0;        ///< with its object, or (a fragment) with the object it overlaps most
  std::string overlaps;  ///< a fragment: the object it overlaps most ("" none)
  int32_t scene = -1;
};
constexpr int kMaxK = 25;

struct TestOptions {
  int scenes_per_object = 10;
  int distractors_max = 2;        ///< other-class objects beside the target (0–max, uniform)
  double occlusion_share = 0.35;  ///< scenes with a distractor between camera and target
  int accumulate_frames = 3;      ///< also test frames merged at each pose (≤ 1: not)
  uint64_t seed = 7;              ///< disjoint from training (different poses and noise)
};
struct TestSet {
  std::vector<TestSample> samples;
  int64_t scenes = 0, objects_visible = 0, objects_segmented = 0, fragments = 0;
};
/// Renders test scenes (each object as the target in scenes_per_object scenes) and classifies
/// every cluster against `store`.
TestSet renderTestSet(const std::vector<CatalogObject>& objects, const ModelStore& store,
                      const TrainOptions& o, const TestOptions& t,
                      const std::function<void(int64_t, int64_t)>& progress = {});

/// Precision and recall per class at each K = 1..kMaxK (index K−1), over the samples of one
/// mode (TestSample::mode). Precision is NaN for a class never predicted.
struct PrCurves {
  std::vector<std::string> classes;
  std::vector<std::vector<double>> precision, recall;  ///< [class][K−1]
  std::vector<std::vector<int64_t>> confusion;         ///< at chosen_k: [truth][predicted], +1
                                                       ///< row/col for none/unknown
  int chosen_k = 0;
  std::string k_rule;
  double accuracy_at_k = 0;           ///< of samples with a true class
  std::vector<double> accuracy_by_k;  ///< the same at each K = 1..kMaxK
};
/// `fixed_k` > 0: report at that K instead of choosing one.
PrCurves prCurves(const TestSet& t, const std::vector<std::string>& classes, int mode,
                  double unknown_distance, double min_precision = 0.75, int fixed_k = 0);

/// Fig. 11-like plot: precision and recall against K, one colour per class.
void plotPrCurves(const PrCurves& pr, const std::string& title, const std::string& png);
/// The confusion matrix at the chosen K as a PNG (shaded cells) and a Markdown table.
void plotConfusion(const PrCurves& pr, const std::string& title, const std::string& png);
std::string confusionMarkdown(const PrCurves& pr);

}  // namespace vantage::training
