// vantage train: a recognition model store from the object catalogue (paper §5.1), with K and
// the unknown distance chosen on rendered test scenes disjoint from training (§5.2, Fig. 11):
// the flags into vantage::training's options, its store written atomically, a summary printed.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "vantage/config/catalog.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/hash.h"
#include "vantage/training/store.h"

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

/// The flags as the library's options, each checked before the first frame is rendered.
training::StoreOptions storeOptions(const TrainArgs& a) {
  training::StoreOptions so;
  training::TrainOptions& o = so.train;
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
  so.test_scenes = a.test_scenes;
  so.accumulate = a.accumulate;
  so.catalog_path = a.catalog;
  return so;
}

void printSummary(const TrainArgs& a, const training::TrainedStore& made,
                  const training::TrainingSet& ts, size_t objects, double seconds) {
  const ModelStoreInfo& info = made.info;
  std::cout << "trained " << made.signatures << " signatures of " << info.classes.size()
            << " classes from " << objects << " objects (" << ts.failed << " of " << ts.views
            << " views gave none); K = " << info.k << " (" << info.k_source
            << "); unknown beyond χ² " << fmt(info.unknown_distance) << "; wrote " << a.out
            << " in " << fmt(seconds, 1) << " s\n";
  if (made.tested)
    std::cout << "test: " << made.objects_segmented << " of " << made.objects_visible
              << " visible objects segmented, accuracy " << fmt(made.accuracy_at_k)
              << " at K = " << info.k
              << (a.accumulate > 1
                      ? "; " + std::to_string(a.accumulate) +
                            " frames merged per pixel: " + fmt(made.accuracy_pixel_mean) +
                            ", by voxels: " + fmt(made.accuracy_voxel)
                      : std::string())
              << "\n";
}

int runTrain(const TrainArgs& a) {
  const training::StoreOptions so = storeOptions(a);
  const fs::path out(a.out);
  checkOutput(out, a.force, ModelStore::isStore);
  const std::vector<CatalogObject> objects =
      training::selectObjects(config::loadCatalog(a.catalog, a.objects_dir), a.only);

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const training::StoreProgress progress = [&](const char* what, int64_t done, int64_t total) {
    if (!a.quiet)
      std::cerr << "[vantage] train: " << what << " " << done << "/" << total << " ("
                << fmt(elapsed(), 0) << " s)\n";
  };
  const training::TrainingSet ts = training::renderTrainingSet(
      objects, so.train,
      [&](int64_t done, int64_t total) { progress("training views", done, total); });
  training::checkTrainingSet(ts);

  AtomicOutputs outs(a.force);
  training::TrainedStore made;
  outs.folder(
      out,
      [&](const fs::path& tmp) {
        made = training::writeStore(tmp, objects, ts, so, progress, [&] {
          return json{{"vantage_version", VANTAGE_VERSION},
                      {"command", commandLine()},
                      {"created_utc", utcNow()},
                      {"seconds", elapsed()}};
        });
      },
      ModelStore::isStore);
  outs.commit();
  printSummary(a, made, ts, objects.size(), elapsed());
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
  c->add_option("--seed", a->seed, "noise and test-scene seed (default 1)")->check(seedValidator());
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
