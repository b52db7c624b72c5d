#pragma once
/// @file store.h
/// A recognition model store trained from catalogue objects (paper §5.1–5.2), and the rules that
/// make it: which objects, the training views' signatures (train.h), the unknown distance from
/// the training data alone, and K from precision and recall on rendered test scenes disjoint
/// from training (the paper's rule: the largest K that keeps every class's precision above 0.75).
/// `vantage train` parses its flags into StoreOptions, calls these and prints what they made.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vantage/perception/recognize.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/training/train.h"

namespace vantage::training {

struct StoreOptions {
  TrainOptions train = trainDefaults();  ///< the views, the camera and its noise (and seed)
  /// Test scenes per object for precision/recall and K; 0: none, and K = 12 (or the number of
  /// signatures, when fewer). The scenes are seeded by mixSeed(train.render.noise.seed, 0x7e57).
  int test_scenes = 10;
  /// Also test this many frames merged per pose (per pixel and by voxels); ≤ 1: single frames.
  int accumulate = 3;
  std::string catalog_path;  ///< the catalogue the objects came from, recorded with its hash
};

/// The objects of `catalog` to train: all of them, or those whose name or class is in `only`.
/// Each one's mesh is loaded here, so a missing mesh fails before any work.
/// @throws Error for a name in `only` the catalogue does not know (ObjectCatalog::find), or when
///         no object is left.
std::vector<CatalogObject> selectObjects(const ObjectCatalog& catalog,
                                         const std::vector<std::string>& only);

/// @throws Error when no view gave a signature, or an object has none (with an example of why).
void checkTrainingSet(const TrainingSet& ts);

/// The unknown distance from the training data alone: twice the 99th percentile of each
/// signature's χ² distance to its nearest other training signature (exact search). Sets
/// info->unknown_distance and info->unknown_rule.
void chooseUnknownDistance(const ModelStore& store, ModelStoreInfo* info);

/// K from the single-frame curves of `scenes` test scenes (pr.chosen_k, by prCurves' rule), at
/// most the store's `signatures` (a vote over more neighbours than the store holds is the same
/// vote, and the reader refuses such a K): sets info->k and info->k_source.
void chooseK(const PrCurves& pr, int64_t scenes, int64_t signatures, ModelStoreInfo* info);

/// What writeStore made, for the caller to report.
struct TrainedStore {
  ModelStoreInfo info;  ///< classes, objects, K and its source, the unknown distance and its rule
  int64_t signatures = 0;
  bool tested = false;  ///< test scenes were rendered (StoreOptions::test_scenes > 0)
  int64_t objects_visible = 0, objects_segmented = 0;  ///< in the test scenes' first frames
  double accuracy_at_k = 0;                            ///< single frames, at K
  /// Frames merged per pose, at the single-frame K (NaN unless accumulate > 1).
  double accuracy_pixel_mean = std::numeric_limits<double>::quiet_NaN();
  double accuracy_voxel = std::numeric_limits<double>::quiet_NaN();
};

/// Progress of a long stage ("training views", "test scenes"): done of total.
using StoreProgress = std::function<void(const char* what, int64_t done, int64_t total)>;

/// Writes the model store of `ts` (renderTrainingSet of `objects`, checked) into the empty
/// folder `folder` (e.g. AtomicOutputs' staging folder): its signatures and index, the unknown
/// distance, and with test scenes K, the plots pr_curves.png and confusion.png, confusion.md and
/// every test cluster (test_samples.csv, not read by vantage). The manifest's extra record is
/// `provenance()` (called last, so its times can cover the work; {} when not given) with the
/// training's record ("training") and the test's ("evaluation") added.
/// @throws Error as ModelStore::write, renderTestSet.
TrainedStore writeStore(const std::filesystem::path& folder,
                        const std::vector<CatalogObject>& objects, const TrainingSet& ts,
                        const StoreOptions& o, const StoreProgress& progress = {},
                        const std::function<nlohmann::json()>& provenance = {});

}  // namespace vantage::training
