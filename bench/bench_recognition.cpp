// Recognition speed on one core (paper §5: it runs at every view): segmentation + VFH + K-NN on
// 640×480 frames, stage by stage, against PCL's plain tutorial pipeline in the same run; and the
// K-NN query over the model store, FLANN's kd-tree against brute force. Usage:
//   bench_recognition MODELS/ [--runs 5] [--mosd ../shared/data/pcd_tabletop/mosd]
// Frames: the real mOSD learn frames (no pose: the largest plane) and rendered scenes of the
// training table with three catalogue objects (pose known), noise nguyen2012.
//   baseline: every second pixel, RANSAC 1 cm, hull of every inlier, prism from 1 cm, Euclidean
//             clustering at 1 cm (eval_segmentation's baseline), then per cluster PCL's
//             NormalEstimation (radius 3 cm, every point, as the VFH tutorial), VFHEstimation
//             and a brute-force χ² scan of the store;
//   vantage:  segmentTabletop's defaults, vfhSignature (5 mm voxels, normals at 2 cm),
//             ModelStore::classify (FLANN single kd-tree, exact).
#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"
#include "vantage/training/train.h"

namespace fs = std::filesystem;
using namespace vantage;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Frame {
  std::string name;
  PointCloud cloud;
  SegmentOptions options;
};

/// The tutorial's descriptor: normals over every point of the cluster, then VFH.
std::vector<float> tutorialVfh(const PointCloud& cloud, const std::vector<int32_t>& idx) {
  using C = pcl::PointCloud<pcl::PointXYZ>;
  C::Ptr pts(new C);
  for (const int32_t i : idx) {
    const auto& p = cloud.points[static_cast<size_t>(i)];
    pts->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  }
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr n(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(pts);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(0.03);
  ne.compute(*n);
  pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud(pts);
  vfh.setInputNormals(n);
  vfh.setSearchMethod(tree);
  pcl::PointCloud<pcl::VFHSignature308> out;
  vfh.compute(out);
  return std::vector<float>(out[0].histogram, out[0].histogram + kVfhBins);
}

/// Command-line options.
struct Options {
  std::string models;
  std::string mosd = "../shared/data/pcd_tabletop/mosd";
  std::string milk = "../shared/data/pcd_tabletop/pcl_test/milk.pcd";
  int runs = 5;
};

/// Reads the command line; throws Error with the usage when the model store is missing.
Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc)
      o.runs = std::atoi(argv[++i]);
    else if (a == "--mosd" && i + 1 < argc)
      o.mosd = argv[++i];
    else if (a == "--milk" && i + 1 < argc)
      o.milk = argv[++i];
    else if (o.models.empty())
      o.models = a;
    else
      throw Error("usage: bench_recognition MODELS/ [--runs N] [--mosd DIR]");
  }
  if (o.models.empty()) throw Error("usage: bench_recognition MODELS/ [--runs N] [--mosd DIR]");
  return o;
}

/// The real mOSD frames in `mosd` (if it is a folder), in the sensor frame, sorted by name.
std::vector<Frame> mosdFrames(const std::string& mosd) {
  std::vector<Frame> frames;
  if (fs::is_directory(mosd))
    for (const auto& e : fs::directory_iterator(mosd))
      if (e.path().extension() == ".pcd") {
        Frame f{e.path().filename().string(), readPcd(e.path()), {}};
        f.cloud.sensor_pose = Eigen::Isometry3d::Identity();
        frames.push_back(std::move(f));
      }
  std::sort(frames.begin(), frames.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return frames;
}

/// Appends four rendered frames to *frames: three objects on the training table, seen from
/// 1.2–1.6 m.
void addRenderedFrames(std::vector<Frame>* frames) {
  const char* names[][3] = {{"mug", "cracker_box", "coke_can"},
                            {"bowl", "mustard_bottle", "foam_brick"},
                            {"master_chef_can", "plastic_cup", "sugar_box"},
                            {"soup_can", "gelatin_box", "wood_cube_5cm"}};
  const ObjectCatalog cat =
      loadObjectCatalog(fs::path(VANTAGE_SOURCE_DIR) / "maps/objects.yaml",
                        fs::path(VANTAGE_SOURCE_DIR) / "../shared/data/objects");
  training::TrainOptions o = training::trainDefaults();
  for (int s = 0; s < 4; ++s) {
    World w = training::tableWorld(o);
    for (int j = 0; j < 3; ++j) {
      Eigen::Affine3d P = Eigen::Affine3d::Identity();
      P.translate(Eigen::Vector3d(-0.2 + 0.2 * j, 0.05 * (j - 1), o.table_height_m));
      P.rotate(Eigen::AngleAxisd(0.7 * j + s, Eigen::Vector3d::UnitZ()));
      w.addObject(names[s][j], "object", objectMesh(cat.find(names[s][j])), P);
    }
    const double az = 0.4 + 1.3 * s, d = 1.2 + 0.13 * s;
    const Eigen::Isometry3d T = training::lookAt({d * std::cos(az), d * std::sin(az), 1.2},
                                                 {0, 0, o.table_height_m + 0.08});
    o.render.noise.seed = 100 + s;
    Frame f{"rendered_" + std::to_string(s), DepthRenderer(w).render(o.camera, T, o.render).cloud,
            supportAt(o.segment, T, o.table_height_m, o.table_height_m)};
    frames->push_back(std::move(f));
  }
}

/// Stage times (ms) of one frame, by stage name, one entry per run.
using StageTimes = std::map<std::string, std::vector<double>>;

/// One run of vantage's pipeline on `f` (segmentTabletop, vfhSignature, classify), timed into
/// *t; @return the clusters found.
size_t timeVantage(const Frame& f, const ModelStore& store, StageTimes* t) {
  const auto t0 = Clock::now();
  const TabletopSegmentation s = segmentTabletop(f.cloud, f.options);
  const auto t1 = Clock::now();
  double describe = 0, match = 0;
  for (const auto& c : s.clusters) {
    const auto a = Clock::now();
    const std::vector<float> sig = vfhSignature(f.cloud, c, store.info().descriptor);
    const auto b = Clock::now();
    if (!sig.empty()) store.classify(sig.data(), store.info().k);
    describe += ms(a, b);
    match += ms(b, Clock::now());
  }
  for (const auto& [stage, sec] : s.seconds) (*t)[stage].push_back(1000 * sec);
  (*t)["describe"].push_back(describe);
  (*t)["match"].push_back(match);
  (*t)["total"].push_back(ms(t0, Clock::now()));
  (void)t1;
  return s.clusters.size();
}

/// Every second pixel of `cloud`, as an unorganized cloud (the baseline's input).
PointCloud halfResolution(const PointCloud& cloud) {
  PointCloud half;
  for (int v = 0; v < cloud.height; v += 2)
    for (int u = 0; u < cloud.width; u += 2)
      half.points.push_back(cloud.points[static_cast<size_t>(v) * cloud.width + u]);
  half.width = static_cast<int32_t>(half.points.size());
  half.height = 1;
  return half;
}

/// One run of the baseline on `f` (half resolution, PCL's tutorial pipeline, brute-force
/// match), timed into *t; building its input is not timed.
void timeBaseline(const Frame& f, const ModelStore& store, StageTimes* t) {
  const PointCloud half = halfResolution(f.cloud);
  SegmentOptions base = f.options;
  base.plane_stride_px = 1;
  base.min_height_m = 0.01;
  base.organized = false;
  base.hull_of_largest_piece = false;
  base.merge_gap_m = 0;
  base.min_cluster_points = 40;
  const auto t0 = Clock::now();
  const TabletopSegmentation b = segmentTabletop(half, base);
  const auto t1 = Clock::now();
  double bd = 0, bm = 0;
  for (const auto& c : b.clusters) {
    const auto a = Clock::now();
    const std::vector<float> sig = tutorialVfh(half, c);
    const auto m = Clock::now();
    store.nearestExact(sig.data(), store.info().k);
    bd += ms(a, m);
    bm += ms(m, Clock::now());
  }
  (*t)["b_segment"].push_back(ms(t0, t1));
  (*t)["b_describe"].push_back(bd);
  (*t)["b_match"].push_back(bm);
  (*t)["b_total"].push_back(ms(t0, Clock::now()));
}

/// Times both pipelines on every frame, `runs` times each, printing a row per frame and the
/// median over frames.
void benchFrames(const std::vector<Frame>& frames, const ModelStore& store, int runs) {
  std::vector<double> totals, base_totals;
  for (const Frame& f : frames) {
    StageTimes t;
    size_t clusters = 0;
    for (int r = 0; r < runs; ++r) {
      clusters = timeVantage(f, store, &t);
      // The baseline, on the same frame.
      timeBaseline(f, store, &t);
    }
    const double tot = median(t["total"]), btot = median(t["b_total"]);
    totals.push_back(tot);
    base_totals.push_back(btot);
    std::cout << std::fixed << std::setprecision(1) << "| " << f.name << " | " << clusters << " | "
              << median(t["plane"]) << " | " << median(t["hull"]) << " | " << median(t["prism"])
              << " | " << median(t["clusters"]) << " | " << median(t["describe"]) << " | "
              << median(t["match"]) << " | " << tot << " | " << median(t["b_segment"]) << " | "
              << median(t["b_describe"]) << " | " << median(t["b_match"]) << " | " << btot << " | "
              << std::setprecision(2) << btot / tot << "× |\n";
  }
  std::cout << std::fixed << std::setprecision(1) << "\nMedian over frames: vantage "
            << median(totals) << " ms, baseline " << median(base_totals) << " ms per frame.\n";
}

/// K-NN: each stored signature as a query for its nearest other signature, FLANN's kd-tree
/// against brute force; prints the table and how often they agree.
void benchKnn(const ModelStore& store) {
  std::vector<double> tree_us, exact_us;
  int same = 0, same_vote = 0;
  const int k = store.info().k;
  for (int64_t i = 0; i < store.size(); ++i) {
    const float* q = store.signature(i);
    auto a = Clock::now();
    const auto nn = store.nearest(q, k + 1);
    auto b = Clock::now();
    const auto ex = store.nearestExact(q, k + 1);
    auto c = Clock::now();
    tree_us.push_back(1000 * ms(a, b));
    exact_us.push_back(1000 * ms(b, c));
    auto others = [&](const std::vector<Neighbour>& v) {
      std::vector<Neighbour> o;
      for (const auto& n : v)
        if (n.signature != i && static_cast<int>(o.size()) < k) o.push_back(n);
      return o;
    };
    const auto tn = others(nn), en = others(ex);
    same += !tn.empty() && !en.empty() && tn[0].signature == en[0].signature;
    same_vote += voteNeighbours(tn, store.info().classes, 0).label ==
                 voteNeighbours(en, store.info().classes, 0).label;
  }
  std::cout << "\n| K-NN over " << store.size() << " signatures (K = " << k
            << ", leave-one-out queries) | median µs | p90 µs |\n|---|---|---|\n"
            << std::setprecision(0) << "| FLANN single kd-tree (exact, leaf "
            << store.info().index_leaf_size << ") | " << median(tree_us) << " | ";
  std::sort(tree_us.begin(), tree_us.end());
  std::sort(exact_us.begin(), exact_us.end());
  std::cout << tree_us[tree_us.size() * 9 / 10] << " |\n| brute-force χ² | " << median(exact_us)
            << " | " << exact_us[exact_us.size() * 9 / 10] << " |\n\n"
            << "The kd-tree found the exact nearest other signature for " << std::setprecision(1)
            << 100.0 * same / store.size() << "% of the queries and the same K-vote class for "
            << 100.0 * same_vote / store.size() << "%; speed-up " << std::setprecision(1)
            << median(exact_us) / median(tree_us) << "×.\n";
}

/// The real milk carton (PCL's segmented model cloud, seen from its VIEWPOINT at ~0.75 m):
/// prints what a store trained on rendered meshes makes of a real tetrapack, if `milk` exists.
void classifyMilk(const ModelStore& store, const std::string& milk) {
  if (!fs::exists(milk)) return;
  const PointCloud c = readPcd(milk);
  std::vector<int32_t> all(c.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int32_t>(i);
  const std::vector<float> sig = vfhSignature(c, all, store.info().descriptor);
  std::cout << "\n| real milk carton (" << fs::path(milk).filename().string()
            << ", tetrapack) | class | nearest χ² | votes |\n|---|---|---|---|\n";
  for (const int kk : {1, 5, 12, store.info().k}) {
    const Classification r = store.classify(sig.data(), kk);
    std::cout << "| K = " << kk << " | " << r.cls << " | " << std::setprecision(1)
              << r.nearest_distance << " |";
    for (const auto& [n, v] : r.votes_by_class) std::cout << " " << n << " " << v;
    std::cout << " |\n";
  }
}
}  // namespace

int main(int argc, char** argv) {
  try {
    const Options opt = parseOptions(argc, argv);
    const tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
    const ModelStore store = ModelStore::load(opt.models);
    std::vector<Frame> frames = mosdFrames(opt.mosd);
    addRenderedFrames(&frames);

    std::cout << "# Recognition speed, one core\n\n"
              << "Model store " << opt.models << ": " << store.size() << " signatures, "
              << store.info().classes.size() << " classes, K = " << store.info().k
              << ". Medians of " << opt.runs << " runs per frame (ms).\n\n"
              << "| frame | clusters | vantage plane | hull | prism | clusters | describe | "
                 "match | vantage total | baseline segment | baseline describe | baseline "
                 "match | baseline total | ratio |\n|---|---|---|---|---|---|---|---|---|---|---|"
                 "---|---|---|\n";
    benchFrames(frames, store, opt.runs);
    benchKnn(store);
    classifyMilk(store, opt.milk);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_recognition: " << e.what() << "\n";
    return 1;
  }
}
