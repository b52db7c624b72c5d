// Searches with recognition in the loop (find_search.h).
#include "vantage/sim/find_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "vantage/core/error.h"
#include "vantage/perception/recognize_in_map.h"
#include "vantage/perception/segment.h"
#include "vantage/training/train.h"

namespace vantage::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

FindScene placeFindScene(const Bundle& b, const World& base, const ObjectCatalog& catalog,
                         const Semantics& semantics, const FindOptions& o, uint64_t seed) {
  std::vector<const CatalogObject*> targets, others;
  for (const auto& obj : catalog.objects)
    (obj.cls == o.target_class ? targets : others).push_back(&obj);
  if (targets.empty()) {
    std::string list;
    for (const auto& obj : catalog.objects)
      if (list.find(obj.cls) == std::string::npos) list += (list.empty() ? "" : ", ") + obj.cls;
    throw Error("--find " + o.target_class + ": no object of that class in " +
                catalog.source.string() + " (classes: " + list + ")");
  }
  if (b.cells() == 0) throw Error("the bundle has no container cell to put an object on");
  FindScene scene;
  scene.world = base;
  const ObjectPlacer placer(base, semantics, b.manifest.camera.floor_height_m);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> cell(0, b.cells() - 1);
  std::uniform_real_distribution<double> yaw(0, 2 * kPi);
  const float* t = b.targets.as<float>();
  auto place = [&](const CatalogObject& obj) -> bool {
    for (int tries = 0; tries < 200; ++tries) {
      const int64_t c = cell(rng);
      const double x = t[4 * c], y = t[4 * c + 1], z = t[4 * c + 2];
      bool clear = true;
      for (const auto& p : scene.objects)
        clear &= std::hypot(p.x_m - x, p.y_m - y) >= o.min_separation_m;
      if (!clear) continue;
      // The surface under the cell's centre must be the cell's own (a voxel overhanging a
      // table's edge has the floor under its centre).
      double zs = 0;
      size_t under = 0;
      bool horizontal = false;
      if (!placer.surfaceAt(x, y, z + 0.1, &zs, &under, &horizontal) || !horizontal ||
          std::abs(zs - z) > 2 * b.resolution_m)
        continue;
      try {
        const PlacedObject p = placer.place(&scene.world, obj, x, y, yaw(rng), z + 0.1);
        if (scene.objects.empty()) scene.target_cell = c;
        scene.objects.push_back(p);
        return true;
      } catch (const Error&) {
        // Not a container's surface by the semantics' height bands: the next cell.
      }
    }
    return false;
  };
  std::uniform_int_distribution<size_t> pick_target(0, targets.size() - 1);
  if (!place(*targets[pick_target(rng)]))
    throw Error("--find: no container cell of the bundle takes the " + o.target_class +
                " (tried 200 cells); was the bundle baked from a map of this world?");
  if (!others.empty()) {
    std::uniform_int_distribution<size_t> pick(0, others.size() - 1);
    for (int d = 0; d < o.distractors; ++d) place(*others[pick(rng)]);
  }
  return scene;
}

RecognitionSensor::RecognitionSensor(const Bundle& b, const FindScene& scene,
                                     const ModelStore& store, const RenderOptions& render,
                                     const FindOptions& o)
    : b_(&b),
      scene_(&scene),
      store_(&store),
      o_(o),
      render_(render),
      rendered_(b, scene.world, render),
      target_label_(store.classIndex(o.target_class)) {
  if (o_.k <= 0) o_.k = store.info().k;
  // Training views look at the object from up to its farthest distance and ~0.8 m above it.
  if (store.info().max_training_distance_m > 0)
    o_.trained_range_m = std::hypot(store.info().max_training_distance_m, 0.8);
  const auto tops = containerTopRange(b);
  if (!tops) throw Error("the bundle has no container cell to search");
  tops_ = *tops;
}

Sensor RecognitionSensor::sensor() {
  return [this](int64_t v) { return see(v); };
}

StopFn RecognitionSensor::stop() {
  return [this](int64_t) -> std::string {
    if (!result_.stopped) return "";
    return result_.correct
               ? "recognised the " + o_.target_class
               : "false stop: recognised a " + o_.target_class + " at " + result_.detected_on;
  };
}

std::vector<int32_t> RecognitionSensor::see(int64_t viewpoint) {
  RenderedFrame f;
  const Observation obs = rendered_.observeViewpoint(viewpoint, &f);
  ++result_.views;
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d T = b_->cameraPose(viewpoint);
  const PlacedObject& target = scene_->objects.front();
  SegmentOptions so;
  const int64_t target_px = std::count(f.object_of_pixel.begin(), f.object_of_pixel.end(),
                                       static_cast<int32_t>(target.world_object));
  const bool visible = target_px >= so.min_cluster_points;
  result_.views_target_visible += visible;
  so = supportAt(so, T, tops_[0], tops_[1]);
  so.max_supports = o_.max_supports;
  // Clusters of the target class in a cloud, as map-frame centroids; `target_class` gets what
  // the cluster that is the target (IoU ≥ 0.5 with its pixels) was taken for ("" none is).
  const std::vector<int32_t> truth =
      visible ? training::standingPixels(f.cloud, f.object_of_pixel, T, target.z_m, so)
              : std::vector<int32_t>{};
  MapRecognitionOptions mo;  // recognizeInMap puts the support at the container tops (so's)
  mo.segment.max_supports = o_.max_supports;
  mo.k = o_.k;
  auto detect = [&](const PointCloud& cloud, std::string* target_class) {
    std::vector<Eigen::Vector3d> hits;
    const MapRecognition r = recognizeInMap(cloud, T, b_, store_, mo);
    std::vector<training::ClusterMatch> m;
    if (target_class && visible)
      m = training::matchClusters(r.segmentation, truth, {target.world_object}, 0.5);
    for (size_t k = 0; k < r.clusters.size(); ++k) {
      const Classification& c = r.clusters[k].classification;
      if (k < m.size() && m[k].object >= 0) *target_class = c.cls;
      if (c.unknown || c.label != target_label_) continue;
      hits.push_back(r.centroids_map[k]);  // largest first
    }
    return hits;
  };
  // The paper merges several frames because one Kinect frame is noisy: at 30 Hz a few more at
  // the pose cost a fraction of the dwell. Recognition runs on their per-pixel mean.
  std::vector<PointCloud> frames{f.cloud};
  for (int r = 1; r < o_.frames_per_view; ++r)
    frames.push_back(rendered_.frame(viewpoint, static_cast<uint64_t>(r)).cloud);
  std::string taken_for;
  const std::vector<Eigen::Vector3d> hits = detect(
      frames.size() > 1 ? accumulateFrames(frames, Accumulation::kPixelMean) : f.cloud, &taken_for);
  std::optional<Eigen::Vector3d> confirmed;
  if (!hits.empty()) {
    ++result_.candidates;
    confirmed = hits.front();
  }
  if (confirmed) {
    result_.stopped = true;
    result_.correct =
        std::hypot(confirmed->x() - target.x_m, confirmed->y() - target.y_m) <= o_.match_radius_m;
    result_.detected_on = "no object (a fragment or a piece of furniture)";
    for (const auto& p : scene_->objects)
      if (std::hypot(confirmed->x() - p.x_m, confirmed->y() - p.y_m) <= o_.match_radius_m) {
        result_.detected_on = &p == &target ? "the target" : p.name;
        break;
      }
  }
  if (visible && !(confirmed && result_.correct)) {
    // Why the target in view was missed.
    ++result_.misses;
    const double range =
        (T.translation() - Eigen::Vector3d(target.x_m, target.y_m, target.z_m)).norm();
    if (range > o_.trained_range_m)
      ++result_.missed_beyond_range;
    else if (taken_for.empty())
      ++result_.missed_unsegmented;
    else if (taken_for != o_.target_class)
      ++result_.missed_as[taken_for];
    else
      ++result_.missed_as["(another cluster taken first)"];
  }
  result_.recognition_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return obs.seen_cells;
}

FindTrial runFindTrial(const Bundle& b, const FindScene& scene, const ModelStore& store,
                       const Pose2& start, Policy policy, const RobotOptions& r,
                       const RenderOptions& render, const FindOptions& o, const Episode& ideal) {
  FindTrial t;
  RecognitionSensor sensor(b, scene, store, render, o);
  t.episode = runEpisode(b, start, policy, r, 5000, sensor.sensor(), 3, sensor.stop());
  t.result = sensor.result();
  if (scene.target_cell >= 0 && static_cast<size_t>(scene.target_cell) < ideal.first_seen_s.size())
    t.ideal_find_s = ideal.first_seen_s[static_cast<size_t>(scene.target_cell)];
  return t;
}

}  // namespace vantage::sim
