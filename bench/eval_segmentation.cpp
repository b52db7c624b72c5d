// Tabletop segmentation against the labelled real Kinect frames (mOSD learn*.pcd). Usage:
//   eval_segmentation [--out out/segmentation] ../shared/data/pcd_tabletop/mosd
// Labels: 0 NaN, 1–9 table, 10·k + j part j of object k − 1 (parts merged into one object).
// An object is found when one cluster covers it with IoU ≥ 0.5; a cluster is correct when it
// covers some object with IoU ≥ 0.5. Each pipeline is scored on the pixels it segments.
//   baseline: the straightforward pipeline (PCL's tutorial): every second pixel, RANSAC 1 cm,
//             the hull of every inlier, prism from 1 cm, Euclidean clustering at 1 cm;
//   vantage:  segmentTabletop's defaults (RANSAC on every second pixel, the hull of the inliers'
//             largest piece, prism above the inlier band, clusters grown over the image with a
//             depth-scaled tolerance, occluded pieces merged by footprint and height).
// VANTAGE_MERGE / VANTAGE_MERGE_H override merge_gap_m / merge_height_m (for the sweep).
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/segment.h"

using namespace vantage;
namespace fs = std::filesystem;

namespace {

struct Score {
  int objects = 0, found = 0, clusters = 0, correct = 0;
  double ms = 0;
  void add(const Score& o) {
    objects += o.objects;
    found += o.found;
    clusters += o.clusters;
    correct += o.correct;
    ms += o.ms;
  }
  std::string text() const {
    std::ostringstream s;
    s << std::fixed << std::setprecision(0) << 100.0 * found / std::max(1, objects) << "% ("
      << found << "/" << objects << ") | " << 100.0 * correct / std::max(1, clusters) << "% ("
      << correct << "/" << clusters << ")";
    return s.str();
  }
};

/// Scores a segmentation of `cloud` whose point i is pixel pixel_of[i] of the labelled frame.
/// `parts`: each labelled part is a ground-truth segment (mOSD's protocol for model-free
/// segmentation: an occluded object seen as two disjoint pieces cannot be one cluster); else the
/// parts of an object are merged.
Score score(const TabletopSegmentation& seg, const std::vector<uint32_t>& gt, int min_object,
            bool parts) {
  auto unit = [parts](uint32_t g) { return parts ? g : g / 10; };
  std::map<uint32_t, int> object_size;
  for (const uint32_t g : gt)
    if (g >= 20) ++object_size[unit(g)];
  Score s;
  std::map<uint32_t, bool> found;
  for (const auto& [obj, size] : object_size)
    if (size >= min_object) {
      ++s.objects;
      found[obj] = false;
    }
  for (const auto& c : seg.clusters) {
    ++s.clusters;
    std::map<uint32_t, int> overlap;
    for (const int32_t i : c)
      if (gt[static_cast<size_t>(i)] >= 20) ++overlap[unit(gt[static_cast<size_t>(i)])];
    bool correct = false;
    for (const auto& [obj, inter] : overlap) {
      const double iou = static_cast<double>(inter) / (c.size() + object_size[obj] - inter);
      if (iou >= 0.5) {
        correct = true;
        if (found.count(obj)) found[obj] = true;
      }
    }
    s.correct += correct;
    if (std::getenv("VANTAGE_DEBUG_SEGMENTS")) {
      std::cerr << "  cluster of " << c.size() << ":";
      for (const auto& [obj, inter] : overlap)
        std::cerr << " obj" << obj << " " << inter << "/" << object_size[obj];
      std::cerr << (correct ? "" : "  <- no match") << "\n";
    }
  }
  if (std::getenv("VANTAGE_DEBUG_SEGMENTS"))
    for (const auto& [obj, f] : found)
      if (!f) std::cerr << "  missed obj" << obj << " of " << object_size[obj] << "\n";
  for (const auto& [obj, f] : found) s.found += f;
  return s;
}

/// Command-line options: where to write the table and the folder of mOSD learn*.pcd frames.
struct Options {
  fs::path out = "out/segmentation";
  fs::path data;
};

/// Reads `--out DIR` and the data folder; returns false (after printing usage) when it is missing.
bool parseOptions(int argc, char** argv, Options* opt) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      opt->out = argv[++i];
    else if (a.rfind("--", 0) != 0)
      opt->data = a;
  }
  if (opt->data.empty()) {
    std::cerr << "usage: eval_segmentation [--out DIR] ../shared/data/pcd_tabletop/mosd\n";
    return false;
  }
  return true;
}

/// Reads frame `p` as a cloud in the sensor frame and its per-pixel ground-truth labels.
void loadLabelledFrame(const fs::path& p, PointCloud* cloud, std::vector<uint32_t>* gt) {
  *cloud = readPcd(p);
  cloud->sensor_pose = Eigen::Isometry3d::Identity();
  pcl::PointCloud<pcl::PointXYZL> labelled;
  if (pcl::io::loadPCDFile(p.string(), labelled) < 0 || labelled.size() != cloud->size())
    throw Error(p.string() + ": labels cannot be read");
  gt->resize(cloud->size());
  for (size_t i = 0; i < gt->size(); ++i) (*gt)[i] = labelled.points[i].label;
}

/// The baseline's input: every second pixel of `cloud`, as an unorganized cloud, and its labels.
void halfResolution(const PointCloud& cloud, const std::vector<uint32_t>& gt, PointCloud* half,
                    std::vector<uint32_t>* gt_half) {
  for (int v = 0; v < cloud.height; v += 2)
    for (int u = 0; u < cloud.width; u += 2) {
      half->points.push_back(cloud.points[static_cast<size_t>(v) * cloud.width + u]);
      gt_half->push_back(gt[static_cast<size_t>(v) * cloud.width + u]);
    }
  half->width = static_cast<int32_t>(half->points.size());
  half->height = 1;
}

/// The straightforward pipeline's options (see the header comment).
SegmentOptions baselineOptions() {
  SegmentOptions base;
  base.plane_stride_px = 1;
  base.min_height_m = 0.01;
  base.organized = false;
  base.hull_of_largest_piece = false;
  base.merge_gap_m = 0;
  base.min_cluster_points = 40;  // 150 at full resolution, a quarter of the pixels here
  return base;
}

/// Segments one labelled frame with both pipelines and scores them: [0] baseline objects,
/// [1] vantage objects, [2] baseline parts, [3] vantage parts; ms in [0] and [1].
std::array<Score, 4> scoreFrame(const PointCloud& cloud, const std::vector<uint32_t>& gt) {
  PointCloud half;
  std::vector<uint32_t> gt_half;
  halfResolution(cloud, gt, &half, &gt_half);
  const SegmentOptions base = baselineOptions();
  std::array<Score, 4> s;
  auto t0 = std::chrono::steady_clock::now();
  const TabletopSegmentation b = segmentTabletop(half, base);
  const double base_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s[0] = score(b, gt_half, 25, false);
  s[2] = score(b, gt_half, 25, true);
  s[0].ms = base_ms;
  // vantage's time includes reading the overrides and scoring, as it always has.
  t0 = std::chrono::steady_clock::now();
  SegmentOptions ours;
  if (const char* c = std::getenv("VANTAGE_MERGE")) ours.merge_gap_m = std::atof(c);
  if (const char* c = std::getenv("VANTAGE_MERGE_H")) ours.merge_height_m = std::atof(c);
  const TabletopSegmentation v = segmentTabletop(cloud, ours);
  s[1] = score(v, gt, 100, false);
  s[3] = score(v, gt, 100, true);
  s[1].ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

/// Appends the per-scene-type and overall summary table to `md`.
void writeSummary(const std::map<std::string, std::array<Score, 4>>& by_kind,
                  const std::array<Score, 4>& total, std::ostringstream* md) {
  *md << "\n| scene type | baseline recall | baseline precision | vantage recall | vantage "
         "precision | parts: baseline recall | parts: baseline precision | parts: vantage recall | "
         "parts: vantage precision |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [kind, s] : by_kind)
    *md << "| " << kind << " | " << s[0].text() << " | " << s[1].text() << " | " << s[2].text()
        << " | " << s[3].text() << " |\n";
  *md << "| **all** | " << total[0].text() << " | " << total[1].text() << " | " << total[2].text()
      << " | " << total[3].text() << " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parseOptions(argc, argv, &opt)) return 2;
  const std::vector<std::pair<std::string, std::string>> frames = {
      {"learn0", "boxes"},        {"learn17", "stacked"},     {"learn25", "occluded"},
      {"learn33", "cylindrical"}, {"learn35", "cylindrical"}, {"learn38", "cylindrical"},
      {"learn41", "cylindrical"}, {"learn44", "cylindrical"}};
  std::ostringstream md;
  md << "Objects (parts merged) / parts (mOSD's model-free protocol): recall = ground-truth "
        "segments one cluster covers with IoU ≥ 0.5; precision = clusters that cover one.\n\n"
        "| frame | scene | baseline recall | baseline precision | baseline ms | vantage recall | "
        "vantage precision | vantage ms | parts: baseline recall | parts: baseline precision | "
        "parts: vantage recall | parts: vantage precision |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::array<Score, 4>> by_kind;
  std::array<Score, 4> total;
  try {
    for (const auto& [name, kind] : frames) {
      const fs::path p = opt.data / (name + ".pcd");
      if (!fs::exists(p)) {
        std::cerr << p.string() << " not found; skipped\n";
        continue;
      }
      PointCloud cloud;
      std::vector<uint32_t> gt;
      loadLabelledFrame(p, &cloud, &gt);
      const std::array<Score, 4> s = scoreFrame(cloud, gt);
      md << "| " << name << " | " << kind << " | " << s[0].text() << " | " << std::fixed
         << std::setprecision(0) << s[0].ms << " | " << s[1].text() << " | " << s[1].ms << " | "
         << s[2].text() << " | " << s[3].text() << " |\n";
      for (int k = 0; k < 4; ++k) {
        by_kind[kind][k].add(s[k]);
        total[k].add(s[k]);
      }
    }
  } catch (const Error& e) {
    std::cerr << "eval_segmentation: error: " << e.what() << "\n";
    return 1;
  }
  writeSummary(by_kind, total, &md);
  fs::create_directories(opt.out);
  std::ofstream(opt.out / "segmentation.md") << md.str();
  std::cout << md.str();
  return 0;
}
