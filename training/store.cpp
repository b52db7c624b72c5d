// A model store from catalogue objects, and the rules that make it (store.h).
#include "vantage/training/store.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"

namespace vantage::training {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// How the training set was made, for the store's manifest.
json trainingRecord(const StoreOptions& so, const TrainingSet& ts) {
  const TrainOptions& o = so.train;
  return {{"views_rendered", ts.views},
          {"views_without_signature", ts.failed},
          {"failures", ts.failures},
          {"azimuths", o.azimuths},
          {"distances_m", o.distances_m},
          {"camera_heights_m", o.camera_heights_m},
          {"table_height_m", o.table_height_m},
          {"noise", noiseModelName(o.render.noise.model)},
          {"disparity_quantization", o.render.noise.quantization.enabled},
          {"seed", o.render.noise.seed},
          {"segmentation",
           {{"plane_threshold_m", o.segment.plane_threshold_m},
            {"cluster_tolerance_m", o.segment.cluster_tolerance_m},
            {"min_cluster_points", o.segment.min_cluster_points},
            {"min_iou", o.min_iou}}},
          {"catalog", {{"path", so.catalog_path}, {"sha256", sha256File(so.catalog_path)}}}};
}

/// The test at K, for the store's manifest.
json evaluationRecord(const TestSet& test, const PrCurves& single,
                      const std::vector<std::string>& classes) {
  json per_class = json::object();
  for (size_t c = 0; c < classes.size(); ++c)
    per_class[classes[c]] = {{"precision", single.precision[c]}, {"recall", single.recall[c]}};
  return {{"scenes", test.scenes},
          {"objects_visible", test.objects_visible},
          {"objects_segmented", test.objects_segmented},
          {"fragments", test.fragments},
          {"chosen_k", single.chosen_k},
          {"k_rule", single.k_rule},
          {"accuracy_at_k", single.accuracy_at_k},
          {"accuracy_by_k", single.accuracy_by_k},
          {"per_class_by_k", per_class},
          {"confusion_at_k", single.confusion}};
}

/// Every test cluster with its truth and its class at K (for whoever wants to look again).
void writeTestSamples(const fs::path& path, const TestSet& test, int k,
                      const ModelStoreInfo& info) {
  std::ofstream samples(path);
  samples << "scene,mode,truth,points,iou,overlaps,nearest_distance,nearest_class,class_at_k\n";
  for (const auto& ts2 : test.samples) {
    const std::vector<Neighbour> nn(
        ts2.neighbours.begin(),
        ts2.neighbours.begin() + std::min<size_t>(static_cast<size_t>(k), ts2.neighbours.size()));
    const Classification c = voteNeighbours(nn, info.classes, info.unknown_distance);
    samples << ts2.scene << ","
            << (ts2.mode == 0   ? "single"
                : ts2.mode == 1 ? "pixel_mean"
                                : "voxel")
            << "," << (ts2.truth >= 0 ? info.classes[ts2.truth] : "none") << "," << ts2.points
            << "," << ts2.iou << "," << ts2.overlaps << ","
            << (nn.empty() ? NAN : nn.front().distance) << ","
            << (nn.empty() ? "" : info.classes[nn.front().label]) << "," << c.cls << "\n";
  }
  finishWrite(samples, path);
}

/// What merging frames at one pose gains, at the single-frame K: the accuracies into `made` and
/// the record, the confusion matrices appended to `md`.
json accumulatedRecord(const TestSet& test, const PrCurves& single, int frames,
                       const ModelStoreInfo& info, std::string* md, TrainedStore* made) {
  const char* names[] = {"", "pixel_mean", "voxel"};
  json acc = {{"frames", frames}};
  for (int mode : {1, 2}) {
    const PrCurves m =
        prCurves(test, info.classes, mode, info.unknown_distance, 0.75, single.chosen_k);
    acc[names[mode]] = {{"accuracy_at_k", m.accuracy_at_k}};
    (mode == 1 ? made->accuracy_pixel_mean : made->accuracy_voxel) = m.accuracy_at_k;
    *md += "\n# Confusion at K = " + std::to_string(single.chosen_k) + ", " +
           std::to_string(frames) + " frames merged per pose (" + names[mode] + ")\n\n" +
           confusionMarkdown(m);
  }
  return acc;
}

/// Test scenes against the store in `folder`: K chosen, the plots, confusion.md and
/// test_samples.csv written; returns the evaluation record.
json testStore(const fs::path& folder, const std::vector<CatalogObject>& objects,
               const ModelStore& store, const StoreOptions& o, const StoreProgress& progress,
               TrainedStore* made) {
  ModelStoreInfo& info = made->info;
  TestOptions to;
  to.scenes_per_object = o.test_scenes;
  to.accumulate_frames = o.accumulate;
  to.seed = mixSeed(o.train.render.noise.seed, 0x7e57);
  std::function<void(int64_t, int64_t)> scenes_done;
  if (progress) scenes_done = [&](int64_t d, int64_t t) { progress("test scenes", d, t); };
  const TestSet test = renderTestSet(objects, store, o.train, to, scenes_done);
  const PrCurves single = prCurves(test, info.classes, 0, info.unknown_distance);
  chooseK(single, test.scenes, store.size(), &info);
  plotPrCurves(single,
               "precision and recall against K (" + std::to_string(test.scenes) +
                   " test scenes, single frames)",
               (folder / "pr_curves.png").string());
  plotConfusion(single, "confusion at K = " + std::to_string(single.chosen_k),
                (folder / "confusion.png").string());
  json evaluation = evaluationRecord(test, single, info.classes);
  std::string md = "# Confusion at K = " + std::to_string(single.chosen_k) +
                   " (single frames)\n\n" + confusionMarkdown(single);
  if (o.accumulate > 1)
    evaluation["accumulated"] = accumulatedRecord(test, single, o.accumulate, info, &md, made);
  writeTestSamples(folder / "test_samples.csv", test, single.chosen_k, info);
  std::ofstream confusion(folder / "confusion.md");
  confusion << md;
  finishWrite(confusion, folder / "confusion.md");
  made->tested = true;
  made->objects_visible = test.objects_visible;
  made->objects_segmented = test.objects_segmented;
  made->accuracy_at_k = single.accuracy_at_k;
  return evaluation;
}

}  // namespace

std::vector<CatalogObject> selectObjects(const ObjectCatalog& catalog,
                                         const std::vector<std::string>& only) {
  std::vector<CatalogObject> objects;
  if (only.empty()) {
    objects = catalog.objects;
  } else {
    std::set<std::string> wanted(only.begin(), only.end());
    for (const auto& name : wanted) catalog.find(name);  // an unknown name is an error here
    for (const auto& obj : catalog.objects)
      if (wanted.count(obj.name) || wanted.count(obj.cls)) objects.push_back(obj);
  }
  if (objects.empty()) throw Error(catalog.source.string() + ": no objects to train");
  for (const auto& obj : objects) objectMesh(obj);  // a missing mesh fails before any work
  return objects;
}

void checkTrainingSet(const TrainingSet& ts) {
  if (ts.data.count() == 0) {
    std::string why = ts.failures.empty() ? "" : ": " + ts.failures.front();
    throw Error("no training view gave a signature" + why);
  }
  for (const auto& mo : ts.objects)
    if (mo.views == 0)
      throw Error("object " + mo.name + ": none of its views gave a signature (" +
                  (ts.failures.empty() ? std::string("?") : ts.failures.front()) + ")");
}

void chooseUnknownDistance(const ModelStore& store, ModelStoreInfo* info) {
  std::vector<double> loo;
  for (int64_t i = 0; i < store.size(); ++i) {
    const auto nn = store.nearest(store.signature(i), 2);  // exact (single kd-tree)
    if (nn.size() == 2) loo.push_back(nn[nn[0].signature == i ? 1 : 0].distance);
  }
  std::sort(loo.begin(), loo.end());
  const double p99 = loo.empty() ? 0 : loo[static_cast<size_t>(0.99 * (loo.size() - 1))];
  info->unknown_distance = 2 * p99;
  info->unknown_rule =
      "2 × the 99th percentile (" + fmt(p99) +
      ") of the training signatures' χ² distance to their nearest other training signature";
}

void chooseK(const PrCurves& pr, int64_t scenes, int64_t signatures, ModelStoreInfo* info) {
  info->k = static_cast<int>(std::clamp<int64_t>(pr.chosen_k, 1, std::max<int64_t>(1, signatures)));
  info->k_source =
      pr.k_rule + ", on " + std::to_string(scenes) + " rendered test scenes disjoint from training";
  if (info->k < pr.chosen_k)
    info->k_source += "; at most the store's " + std::to_string(signatures) + " signatures";
}

TrainedStore writeStore(const fs::path& folder, const std::vector<CatalogObject>& objects,
                        const TrainingSet& ts, const StoreOptions& o, const StoreProgress& progress,
                        const std::function<nlohmann::json()>& provenance) {
  TrainedStore made;
  ModelStoreInfo& info = made.info;
  info.descriptor = o.train.descriptor;
  info.classes = ts.classes;
  info.objects = ts.objects;
  info.k = std::min<int>(12, static_cast<int>(ts.data.count()));
  made.signatures = ts.data.count();
  // Written once to be loaded (the unknown distance and the test search it), then again with
  // what was chosen.
  ModelStore::write(folder, info, ts.data);
  const ModelStore store = ModelStore::load(folder);
  chooseUnknownDistance(store, &info);
  const json training = trainingRecord(o, ts);
  json evaluation;
  if (o.test_scenes > 0) evaluation = testStore(folder, objects, store, o, progress, &made);
  json extra = provenance ? provenance() : json::object();
  extra["training"] = training;
  if (!evaluation.is_null()) extra["evaluation"] = evaluation;
  info.extra_json = extra.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  ModelStore::write(folder, info, ts.data, true);
  // The writer never leaves what the reader refuses: read back before the caller renames it in.
  try {
    ModelStore::load(folder);
  } catch (const Error& e) {
    throw Error(std::string("the model store just trained does not read back (") + e.what() +
                "); nothing was written: please report this with the command line");
  }
  return made;
}

}  // namespace vantage::training
