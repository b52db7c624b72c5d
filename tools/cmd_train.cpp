// vantage train: a recognition model store from the object catalogue (paper §5.1), with K and
// the unknown distance chosen on rendered test scenes disjoint from training (§5.2, Fig. 11).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.h"
#include "train.h"
#include "vantage/config/catalog.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"

namespace vantage::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct TrainArgs {
  std::string catalog, out, objects_dir, noise = "nguyen2012";
  std::vector<std::string> only;
  std::vector<double> distances, heights;
  int azimuths = 24, test_scenes = 10, accumulate = 3;
  uint64_t seed = 1;
  bool force = false, quiet = false;
};

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

int runTrain(const TrainArgs& a) {
  // Everything the command line says is checked before the first frame is rendered.
  train::TrainOptions o = train::trainDefaults();
  o.render.noise.model = parseNoiseModel(a.noise);
  o.render.noise.quantization.enabled = o.render.noise.model != NoiseModel::kNone;
  o.render.noise.seed = a.seed;
  if (a.azimuths < 1 || a.azimuths > 360) throw Error("--azimuths must be in 1..360");
  if (!a.distances.empty()) o.distances_m = a.distances;
  if (!a.heights.empty()) o.camera_heights_m = a.heights;
  for (const double d : o.distances_m)
    if (!(d >= 0.3 && d <= 4.0))
      throw Error("--distances: " + fmt(d) + " m is outside 0.3–4 m (the depth camera's range)");
  for (const double h : o.camera_heights_m)
    if (!(h > o.table_height_m + 0.05 && h <= 3.0))
      throw Error("--heights: " + fmt(h) + " m must be above the table (" +
                  fmt(o.table_height_m, 2) + " m) and at most 3 m");
  o.azimuths = a.azimuths;
  if (a.test_scenes < 0 || a.test_scenes > 1000) throw Error("--test-scenes must be in 0..1000");
  if (a.accumulate < 1 || a.accumulate > 30) throw Error("--accumulate must be in 1..30 frames");
  const fs::path out(a.out);
  checkOutput(out, a.force, ModelStore::isStore);

  const ObjectCatalog catalog = config::loadCatalog(a.catalog, a.objects_dir);
  std::vector<CatalogObject> objects;
  if (a.only.empty()) {
    objects = catalog.objects;
  } else {
    std::set<std::string> wanted(a.only.begin(), a.only.end());
    for (const auto& name : wanted) catalog.find(name);  // an unknown name is an error here
    for (const auto& obj : catalog.objects)
      if (wanted.count(obj.name) || wanted.count(obj.cls)) objects.push_back(obj);
  }
  if (objects.empty()) throw Error(a.catalog + ": no objects to train");
  for (const auto& obj : objects) objectMesh(obj);  // a missing mesh fails before any work

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto progress = [&](const char* what) {
    return [&, what](int64_t done, int64_t total) {
      if (!a.quiet)
        std::cerr << "[vantage] train: " << what << " " << done << "/" << total << " ("
                  << fmt(elapsed(), 0) << " s)\n";
    };
  };
  const train::TrainingSet ts = train::renderTrainingSet(objects, o, progress("training views"));
  if (ts.data.count() == 0) {
    std::string why = ts.failures.empty() ? "" : ": " + ts.failures.front();
    throw Error("no training view gave a signature" + why);
  }
  for (const auto& mo : ts.objects)
    if (mo.views == 0)
      throw Error("object " + mo.name + ": none of its views gave a signature (" +
                  (ts.failures.empty() ? std::string("?") : ts.failures.front()) + ")");

  ModelStoreInfo info;
  info.descriptor = o.descriptor;
  info.classes = ts.classes;
  info.objects = ts.objects;
  info.k = std::min<int>(12, static_cast<int>(ts.data.count()));

  // The unknown distance from the training data alone: twice the 99th percentile of each
  // signature's distance to its nearest other training signature.
  AtomicOutputs outs(a.force);
  json evaluation;
  outs.folder(
      out,
      [&](const fs::path& tmp) {
        ModelStore::write(tmp, info, ts.data);
        const ModelStore store = ModelStore::load(tmp);
        std::vector<double> loo;
        for (int64_t i = 0; i < store.size(); ++i) {
          const auto nn = store.nearest(store.signature(i), 2);  // exact (single kd-tree)
          if (nn.size() == 2) loo.push_back(nn[nn[0].signature == i ? 1 : 0].distance);
        }
        std::sort(loo.begin(), loo.end());
        const double p99 = loo.empty() ? 0 : loo[static_cast<size_t>(0.99 * (loo.size() - 1))];
        info.unknown_distance = 2 * p99;
        info.unknown_rule =
            "2 × the 99th percentile (" + fmt(p99) +
            ") of the training signatures' χ² distance to their nearest other training signature";
        json training = {{"views_rendered", ts.views},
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
                         {"catalog", {{"path", a.catalog}, {"sha256", sha256File(a.catalog)}}}};
        if (a.test_scenes > 0) {
          train::TestOptions to;
          to.scenes_per_object = a.test_scenes;
          to.accumulate_frames = a.accumulate;
          to.seed = mixSeed(a.seed, 0x7e57);
          const train::TestSet test =
              train::renderTestSet(objects, store, o, to, progress("test scenes"));
          const train::PrCurves single =
              train::prCurves(test, info.classes, 0, info.unknown_distance);
          info.k = single.chosen_k;
          info.k_source = single.k_rule + ", on " + std::to_string(test.scenes) +
                          " rendered test scenes disjoint from training";
          train::plotPrCurves(single,
                              "precision and recall against K (" + std::to_string(test.scenes) +
                                  " test scenes, single frames)",
                              (tmp / "pr_curves.png").string());
          train::plotConfusion(single, "confusion at K = " + std::to_string(single.chosen_k),
                               (tmp / "confusion.png").string());
          json per_class = json::object();
          for (size_t c = 0; c < info.classes.size(); ++c)
            per_class[info.classes[c]] = {{"precision", single.precision[c]},
                                          {"recall", single.recall[c]}};
          evaluation = {{"scenes", test.scenes},
                        {"objects_visible", test.objects_visible},
                        {"objects_segmented", test.objects_segmented},
                        {"fragments", test.fragments},
                        {"chosen_k", single.chosen_k},
                        {"k_rule", single.k_rule},
                        {"accuracy_at_k", single.accuracy_at_k},
                        {"accuracy_by_k", single.accuracy_by_k},
                        {"per_class_by_k", per_class},
                        {"confusion_at_k", single.confusion}};
          std::string md = "# Confusion at K = " + std::to_string(single.chosen_k) +
                           " (single frames)\n\n" + train::confusionMarkdown(single);
          if (a.accumulate > 1) {
            // What merging frames at one pose gains, at the single-frame K.
            const char* names[] = {"", "pixel_mean", "voxel"};
            json acc = {{"frames", a.accumulate}};
            for (int mode : {1, 2}) {
              const train::PrCurves m = train::prCurves(
                  test, info.classes, mode, info.unknown_distance, 0.75, single.chosen_k);
              acc[names[mode]] = {{"accuracy_at_k", m.accuracy_at_k}};
              md += "\n# Confusion at K = " + std::to_string(single.chosen_k) + ", " +
                    std::to_string(a.accumulate) + " frames merged per pose (" + names[mode] +
                    ")\n\n" + train::confusionMarkdown(m);
            }
            evaluation["accumulated"] = acc;
          }
          // Every test cluster, for whoever wants to look again (not read by vantage).
          std::ofstream samples(tmp / "test_samples.csv");
          samples
              << "scene,mode,truth,points,iou,overlaps,nearest_distance,nearest_class,class_at_k\n";
          for (const auto& ts2 : test.samples) {
            const std::vector<Neighbour> nn(
                ts2.neighbours.begin(),
                ts2.neighbours.begin() +
                    std::min<size_t>(static_cast<size_t>(single.chosen_k), ts2.neighbours.size()));
            const Classification c = voteNeighbours(nn, info.classes, info.unknown_distance);
            samples << ts2.scene << ","
                    << (ts2.mode == 0   ? "single"
                        : ts2.mode == 1 ? "pixel_mean"
                                        : "voxel")
                    << "," << (ts2.truth >= 0 ? info.classes[ts2.truth] : "none") << ","
                    << ts2.points << "," << ts2.iou << "," << ts2.overlaps << ","
                    << (nn.empty() ? NAN : nn.front().distance) << ","
                    << (nn.empty() ? "" : info.classes[nn.front().label]) << "," << c.cls << "\n";
          }
          finishWrite(samples, tmp / "test_samples.csv");
          std::ofstream confusion(tmp / "confusion.md");
          confusion << md;
          finishWrite(confusion, tmp / "confusion.md");
        }
        json extra = {{"vantage_version", VANTAGE_VERSION},
                      {"command", commandLine()},
                      {"created_utc", utcNow()},
                      {"seconds", elapsed()},
                      {"training", training}};
        if (!evaluation.is_null()) extra["evaluation"] = evaluation;
        info.extra_json = extra.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        ModelStore::write(tmp, info, ts.data, true);
      },
      ModelStore::isStore);
  outs.commit();
  std::cout << "trained " << ts.data.count() << " signatures of " << info.classes.size()
            << " classes from " << objects.size() << " objects (" << ts.failed << " of " << ts.views
            << " views gave none); K = " << info.k << " (" << info.k_source
            << "); unknown beyond χ² " << fmt(info.unknown_distance) << "; wrote " << out.string()
            << " in " << fmt(elapsed(), 1) << " s\n";
  if (!evaluation.is_null())
    std::cout
        << "test: " << evaluation["objects_segmented"] << " of " << evaluation["objects_visible"]
        << " visible objects segmented, accuracy " << fmt(evaluation["accuracy_at_k"].get<double>())
        << " at K = " << info.k
        << (evaluation.contains("accumulated")
                ? "; " + std::to_string(a.accumulate) + " frames merged per pixel: " +
                      fmt(evaluation["accumulated"]["pixel_mean"]["accuracy_at_k"].get<double>()) +
                      ", by voxels: " +
                      fmt(evaluation["accumulated"]["voxel"]["accuracy_at_k"].get<double>())
                : std::string())
        << "\n";
  return 0;
}

}  // namespace

Run addTrainCommand(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* c = app.add_subcommand(
      "train",
      "Train recognition: render each catalogue object on a table from a sphere of views with "
      "Kinect noise, segment and describe each view by VFH, store the signatures with a FLANN "
      "index, and choose K on rendered test scenes (precision/recall curves).");
  c->add_option("objects", a->catalog, "object catalogue (e.g. maps/objects.yaml)")->required();
  c->add_option("-o,--output", a->out, "model store folder to write")->required();
  c->add_option("--objects-dir", a->objects_dir,
                "folder of the meshes (default ../shared/data/objects or $VANTAGE_OBJECTS_DIR)");
  c->add_option("--only", a->only, "train only these objects or classes (comma-separated)")
      ->delimiter(',');
  c->add_option("--noise", a->noise, "nguyen2012 (default), khoshelham2012 or none");
  c->add_option("--seed", a->seed, "noise and test-scene seed (default 1)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--azimuths", a->azimuths, "views around each object (default 24: every 15°)");
  c->add_option("--distances", a->distances,
                "camera distances (m, default 0.7,1.0,1.4,1.9,2.6,3.4)")
      ->delimiter(',');
  c->add_option("--heights", a->heights, "camera heights above the floor (m, default 0.9,1.2,1.5)")
      ->delimiter(',');
  c->add_option("--test-scenes", a->test_scenes,
                "test scenes per object for precision/recall and K (default 10; 0: keep K = 12)");
  c->add_option("--accumulate", a->accumulate,
                "also test this many frames merged per pose (default 3; 1: single frames only)");
  c->add_flag("--force", a->force, "replace an existing model store");
  c->add_flag("-q,--quiet", a->quiet, "no progress lines");
  return [a]() { return runTrain(*a); };
}

}  // namespace vantage::cli
