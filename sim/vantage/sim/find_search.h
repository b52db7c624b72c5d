#pragma once
// Searches that end when the object is recognised (paper §4.3 with §5 in the loop): the target
// and distractors placed on container cells of a world, a depth frame rendered at each view,
// observe() for the explored mask, and segmentation + VFH + K-NN on frames merged per pixel at
// the pose; the search stops at the first view that recognises the target class.
#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vantage/perception/recognize.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/sim/rendered_sensor.h"
#include "vantage/sim/sim.h"

namespace vantage::sim {

struct FindOptions {
  std::string target_class;
  int distractors = 3;            ///< objects of other classes on other container cells
  int frames_per_view = 3;        ///< frames merged per pixel at each view before recognition
  int k = 0;                      ///< 0: the model store's K
  double match_radius_m = 0.15;   ///< a detection this close (xy) to the target is the target
  double min_separation_m = 0.3;  ///< between placed objects
  int max_supports = 3;           ///< container tops segmented per frame (several tables in view)
  /// Misses farther than this count as beyond the training (from the store when it says).
  double trained_range_m = 2.2;
};

/// A world with the target and distractors standing on container cells of a bundle.
struct FindScene {
  World world;
  std::vector<PlacedObject> objects;  ///< [0] is the target
  int64_t target_cell = -1;           ///< the bundle's container cell under the target
};
/// Places the target (a random catalogue object of the target class) and distractors (random
/// objects of other classes) on random container cells, reproducibly from `seed`.
/// @throws Error when the class is in neither the catalogue nor the store, or no cell takes it.
FindScene placeFindScene(const Bundle& b, const World& base, const ObjectCatalog& catalog,
                         const Semantics& semantics, const FindOptions& o, uint64_t seed);

/// What recognition did in one episode.
struct FindResult {
  bool stopped = false;  ///< the search ended on a confirmed detection
  bool correct = false;  ///< …at the target (within match_radius_m), not a distractor or fragment
  std::string detected_on;  ///< what the detection really was: the target, a distractor's name,
                            ///< or "no object"
  int64_t views = 0, views_target_visible = 0, misses = 0;  ///< misses: visible, not recognised
  /// Why: the target farther than trained_range_m from the camera; no cluster was it (another
  /// plane taken, cut by the image border, merged with a neighbour); its cluster taken for
  /// another class (or unknown).
  int64_t missed_beyond_range = 0, missed_unsegmented = 0;
  std::map<std::string, int64_t> missed_as;
  int64_t candidates = 0;    ///< views with a cluster recognised as the target class
  double recognition_s = 0;  ///< compute time of segmentation + VFH + K-NN
};

/// A rendered sensor that also recognises. Use sensor() and stop() in one runEpisode.
class RecognitionSensor {
 public:
  /// scene, store and bundle must outlive the sensor.
  RecognitionSensor(const Bundle& b, const FindScene& scene, const ModelStore& store,
                    const RenderOptions& render, const FindOptions& o);
  Sensor sensor();
  StopFn stop();
  const FindResult& result() const { return result_; }

 private:
  std::vector<int32_t> see(int64_t viewpoint);
  const Bundle* b_;
  const FindScene* scene_;
  const ModelStore* store_;
  FindOptions o_;
  RenderOptions render_;
  RenderedSensor rendered_;
  int32_t target_label_ = -1;
  std::array<double, 2> tops_{};  ///< containerTopRange of the bundle
  FindResult result_;
};

/// One search for the target with recognition in the loop, beside the ideal sensor's.
struct FindTrial {
  Episode episode;
  FindResult result;
  double ideal_find_s = std::numeric_limits<double>::infinity();  ///< the target cell first seen
                                                                  ///< by V under the same policy
};
/// Runs the search from `start` until the target is recognised (or a false stop, or nothing is
/// left); `ideal` is the same policy's ideal-sensor episode from the same start.
FindTrial runFindTrial(const Bundle& b, const FindScene& scene, const ModelStore& store,
                       const Pose2& start, Policy policy, const RobotOptions& r,
                       const RenderOptions& render, const FindOptions& o, const Episode& ideal);

}  // namespace vantage::sim
