// The depth camera and observe(), measured (issue: the depth camera). Usage:
//   bench_sensor [--runs 5] [--views 60] [--out out/bench_sensor] WORLD...
// 1. Noise check: frames of a flat wall at 0.5–4 m and 0/30/60° incidence; σ_z measured by a plane
//    fit against nguyen2012 and khoshelham2012, and the quantised depth step against z²·s/(b·f);
//    noise_check.md and noise_check.png.
// 2. Per world (mapped and baked here, as vantage map/bake do): one 640×480 frame rendered on one
//    core (median over views and runs; rays/s against the bake's own Embree rays/s, occlusion and
//    pixel backends, measured in the same run), observe() on the full frame against PCL's
//    VoxelGrid + a per-voxel cell lookup, and the agreement of observe() on noise-free and noisy
//    frames with the bake's row of V (Jaccard, and where they differ, why).
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "noise_check.h"
#include "vantage/config/semantics.h"
#include "vantage/core/error.h"
#include "vantage/core/image.h"
#include "vantage/perception/observe.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/voxel_map.h"

using namespace vantage;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Series {
  std::string name;
  Rgb colour;
  std::vector<std::array<double, 2>> points;
  bool line;  ///< a line (the formula) or dots (the measurement)
};

/// A line plot with axes, ticks and a legend (x and y from 0).
void plotSeries(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                const std::vector<Series>& series, const fs::path& png) {
  const int W = 900, H = 580, L = 90, R = 250, T = 70, B = 60;
  Image img(W, H);
  double xmax = 0, ymax = 0;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      xmax = std::max(xmax, p[0]);
      ymax = std::max(ymax, p[1]);
    }
  xmax *= 1.05;
  ymax *= 1.1;
  auto X = [&](double x) { return L + (W - L - R) * x / xmax; };
  auto Y = [&](double y) { return H - B - (H - T - B) * y / ymax; };
  img.text(10, 10, title, {0, 0, 0}, 2);
  img.line(L, H - B, W - R, H - B, {0, 0, 0});
  img.line(L, T, L, H - B, {0, 0, 0});
  for (int k = 0; k <= 5; ++k) {
    std::ostringstream a, b;
    a << std::setprecision(2) << xmax * k / 5;
    b << std::setprecision(2) << ymax * k / 5;
    img.line(X(xmax * k / 5), H - B, X(xmax * k / 5), H - B + 5, {0, 0, 0});
    img.text(static_cast<int>(X(xmax * k / 5)) - 10, H - B + 10, a.str(), {0, 0, 0}, 2);
    img.line(L - 5, Y(ymax * k / 5), L, Y(ymax * k / 5), {0, 0, 0});
    img.text(5, static_cast<int>(Y(ymax * k / 5)) - 7, b.str(), {0, 0, 0}, 2);
  }
  img.text(L + 200, H - 25, xlabel, {0, 0, 0}, 2);
  img.text(5, T - 22, ylabel, {0, 0, 0}, 2);
  int legend = T;
  for (const auto& s : series) {
    for (size_t i = 0; i < s.points.size(); ++i) {
      const double x = X(s.points[i][0]), y = Y(s.points[i][1]);
      if (s.line && i > 0)
        img.line(X(s.points[i - 1][0]), Y(s.points[i - 1][1]), x, y, s.colour, 2);
      if (!s.line)
        img.fillRect(static_cast<int>(x) - 4, static_cast<int>(y) - 4, static_cast<int>(x) + 5,
                     static_cast<int>(y) + 5, s.colour);
    }
    if (s.line)
      img.line(W - R + 15, legend + 7, W - R + 45, legend + 7, s.colour, 2);
    else
      img.fillRect(W - R + 25, legend + 3, W - R + 34, legend + 12, s.colour);
    img.text(W - R + 55, legend, s.name, {0, 0, 0}, 2);
    legend += 24;
  }
  img.writePng(png);
}

/// Section 1: the noise check table and plot.
void noiseCheck(const fs::path& out) {
  const double distances[] = {0.5, 1.0, 2.0, 3.0, 4.0};
  const double angles[] = {0.0, 30.0, 60.0};
  const Rgb colours[] = {{31, 119, 180}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189}};
  std::ostringstream md;
  md << "| model | incidence | distance m | measured σ_z mm | formula σ_z mm | ratio |\n"
        "|---|---|---|---|---|---|\n";
  std::vector<Series> series;
  double worst = 0;
  auto row = [&](NoiseModel m, double angle, double d, Series* meas, Series* formula) {
    const auto [got, want] = test::measuredSigma(m, d, angle);
    worst = std::max(worst, std::abs(got / want - 1));
    md << "| " << noiseModelName(m) << " | " << angle << "° | " << d << " | " << std::fixed
       << std::setprecision(2) << 1000 * got << " | " << 1000 * want << " | "
       << std::setprecision(3) << got / want << " |\n"
       << std::defaultfloat;
    meas->points.push_back({d, 1000 * got});
    formula->points.push_back({d, 1000 * want});
  };
  for (size_t a = 0; a < 3; ++a) {
    Series meas{
        "nguyen " + std::to_string(static_cast<int>(angles[a])) + " deg", colours[a], {}, false};
    Series formula{"formula", colours[a], {}, true};
    for (const double d : distances) row(NoiseModel::kNguyen2012, angles[a], d, &meas, &formula);
    series.push_back(formula);
    series.push_back(meas);
  }
  Series km{"khoshelham", colours[3], {}, false}, kf{"formula", colours[3], {}, true};
  for (const double d : distances) row(NoiseModel::kKhoshelham2012, 0.0, d, &km, &kf);
  series.push_back(kf);
  series.push_back(km);
  md << "\n| distance m | measured depth step mm | z²·(1/8)/(b·f) mm | ratio "
        "|\n|---|---|---|---|\n";
  Series qs{"quantisation step", {0, 0, 0}, {}, false}, qf{"formula", {0, 0, 0}, {}, true};
  for (const double d : distances) {
    const auto [got, want] = test::measuredDepthStep(d);
    worst = std::max(worst, std::abs(got / want - 1));
    md << "| " << d << " | " << std::fixed << std::setprecision(2) << 1000 * got << " | "
       << 1000 * want << " | " << std::setprecision(3) << got / want << " |\n"
       << std::defaultfloat;
    qs.points.push_back({d, 1000 * got});
    qf.points.push_back({d, 1000 * want});
  }
  series.push_back(qf);
  series.push_back(qs);
  md << "\nLargest deviation from the formulas: " << std::setprecision(3) << 100 * worst << "%\n";
  std::ofstream(out / "noise_check.md") << md.str();
  plotSeries("Kinect depth noise: measured (dots) against the formulas (lines)", "distance (m)",
             "sigma_z / step (mm)", series, out / "noise_check.png");
  std::cout << "## Noise check\n\n"
            << md.str() << "\n(" << (out / "noise_check.png").string() << ")\n\n";
}

/// Why a cell one side saw and the other did not: edge-on (the camera within 10° of its
/// plane), partly in view (its footprint crosses the image border or the depth range), or
/// neither (an occluding edge: the voxel map's faces and the world's triangles disagree).
enum Why { kEdgeOn, kPartial, kEdge, kWhyCount };

/// Whether each cell is on its container's border (a 4-neighbour column has no cell of the same
/// container within one voxel of its top): there the container's edge face, seen head-on by a
/// camera level with it, puts points within the tolerance of the top.
std::vector<uint8_t> borderCells(const Bundle& b) {
  const float* t = b.targets.as<float>();
  const double r = b.resolution_m;
  std::map<std::pair<int64_t, int64_t>, std::vector<int64_t>> columns;
  auto key = [&](double x, double y) {
    return std::make_pair(static_cast<int64_t>(std::floor(x / r)),
                          static_cast<int64_t>(std::floor(y / r)));
  };
  for (int64_t c = 0; c < b.cells(); ++c) columns[key(t[4 * c], t[4 * c + 1])].push_back(c);
  std::vector<uint8_t> border(static_cast<size_t>(b.cells()), 0);
  for (int64_t c = 0; c < b.cells(); ++c) {
    const auto [i, j] = key(t[4 * c], t[4 * c + 1]);
    for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      bool same = false;
      const auto it = columns.find({i + di, j + dj});
      if (it != columns.end())
        for (const int64_t n : it->second)
          same |= t[4 * n + 3] == t[4 * c + 3] && std::abs(t[4 * n + 2] - t[4 * c + 2]) <= r;
      if (!same) border[static_cast<size_t>(c)] = 1;
    }
  }
  return border;
}

Why classify(const Bundle& b, int64_t viewpoint, const std::array<float, 3>& top) {
  const Eigen::Isometry3d T = b.cameraPose(viewpoint);
  const Eigen::Vector3d c = T.translation();
  const Eigen::Vector3d p(top[0], top[1], top[2]);
  const double elevation = std::asin((c.z() - p.z()) / (c - p).norm()) * 180 / M_PI;
  if (elevation < 10) return kEdgeOn;
  const auto& cam = b.manifest.camera.camera;
  const double h = b.resolution_m / 2;
  int inside = 0;
  for (const double dx : {-h, h})
    for (const double dy : {-h, h}) {
      const Eigen::Vector3d q = T.inverse() * Eigen::Vector3d(p.x() + dx, p.y() + dy, p.z());
      const double u = cam.fx_px * q.x() / q.z() + cam.cx_px,
                   v = cam.fy_px * q.y() / q.z() + cam.cy_px;
      inside += q.z() >= cam.min_range_m && q.z() <= cam.max_range_m && u >= -0.5 &&
                u < cam.width_px - 0.5 && v >= -0.5 && v < cam.height_px - 0.5;
    }
  return inside > 0 && inside < 4 ? kPartial : kEdge;
}

struct WorldRow {
  std::string name;
  int64_t cells = 0, views = 0;
  double render_ms_1core = 0, render_ms_all = 0, rays_per_s_1core = 0;
  double bake_embree_rays_per_s = 0, bake_pixel_rays_per_s = 0;
  double observe_ms = 0, pcl_ms = 0;
  double jaccard_none = 0, jaccard_noisy = 0;
  int64_t v_only[kWhyCount] = {}, seen_only[kWhyCount] = {};
  int64_t seen_only_edge_on_border = 0;  ///< of seen_only[kEdgeOn], cells on a container border
  int64_t seen_only_below_5deg = 0;      ///< of seen_only[kEdgeOn], below the bake's 5°
  int64_t v_cells = 0, seen_cells = 0, both = 0, noisy_v_cells = 0, noisy_seen = 0, noisy_both = 0;
};

/// PCL's way, the baseline: transform the cloud, VoxelGrid at the map resolution, then look up
/// each voxel centroid's cell. @return the cells seen.
std::vector<int32_t> pclObserve(const PointCloud& cloud, const Eigen::Isometry3d& T,
                                const CloudObserver& obs, double leaf) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->points.reserve(cloud.size());
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  for (const auto& p : cloud.points) {
    if (!isFinitePoint(p) || p[2] < 0.5f || p[2] > 4.0f) continue;
    const Eigen::Vector3f q = R * Eigen::Vector3f(p[0], p[1], p[2]) + t;
    in->points.emplace_back(q.x(), q.y(), q.z());
  }
  in->width = static_cast<uint32_t>(in->points.size());
  in->height = 1;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  std::vector<int32_t> cells;
  for (const auto& p : out.points)
    if (const int32_t c = obs.cellAt(p.x, p.y, p.z); c >= 0) cells.push_back(c);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

/// The bake's own Embree rates in this run, into *row: occlusion rays (the default backend, from
/// the bake itself) and pixel rays on every 20th position.
void bakeRates(const VoxelMap& vm, const BakeResult& br, const BakeOptions& bo, WorldRow* row) {
  BakeOptions opt = bo;
  opt.floor_height_m = br.floor_height_m;
  row->bake_embree_rays_per_s = br.visibility_stats.rays / br.visibility_stats.ray_seconds;
  std::vector<int64_t> sample;
  for (int64_t p = 0; p < static_cast<int64_t>(br.viewpoints.positions.size());
       p += std::max<int64_t>(1, br.viewpoints.positions.size() / 20))
    sample.push_back(p);
  BakeOptions pix = opt;
  pix.backend = Backend::kEmbreePixel;
  pix.pixel_step = 4;
  VisibilityStats ps;
  computeVisibility(vm, br.containers.targets, br.viewpoints, pix, &ps, {&sample});
  row->bake_pixel_rays_per_s = ps.rays / ps.ray_seconds;
}

/// The views measured: every k-th viewpoint whose row of V is not empty, about `views` of them.
std::vector<int64_t> chooseViews(const Bundle& b, const PackedRows& vis, int views) {
  std::vector<int64_t> chosen;
  int64_t nonempty = 0;
  for (int64_t v = 0; v < b.viewpoints(); ++v) nonempty += vis.count(v) > 0;
  const int64_t step = std::max<int64_t>(1, nonempty / views);
  for (int64_t v = 0, k = 0; v < b.viewpoints(); ++v)
    if (vis.count(v) > 0 && k++ % step == 0) chosen.push_back(v);
  return chosen;
}

/// Renders view T `runs` times on one core and on all, appending the seconds of each;
/// @return the last frame.
RenderedFrame timeRender(const DepthRenderer& renderer, const kernels::PinholeCamera& cam,
                         const Eigen::Isometry3d& T, int runs, std::vector<double>* one_core,
                         std::vector<double>* all_cores) {
  RenderedFrame f;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    tbb::task_arena(1).execute([&] { f = renderer.render(cam, T, {}); });
    one_core->push_back(seconds(t0, Clock::now()));
    t0 = Clock::now();
    f = renderer.render(cam, T, {});
    all_cores->push_back(seconds(t0, Clock::now()));
  }
  return f;
}

/// Runs observe() and the PCL baseline on `cloud` `runs` times each, alternating, appending the
/// seconds of each; @return observe()'s last answer.
Observation timeObserve(const CloudObserver& obs, const PointCloud& cloud,
                        const Eigen::Isometry3d& T, int runs, double leaf,
                        std::vector<double>* observe_s, std::vector<double>* pcl_s) {
  Observation o;
  std::vector<int32_t> via_pcl;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    o = obs.observe(cloud, T, {});
    observe_s->push_back(seconds(t0, Clock::now()));
    t0 = Clock::now();
    via_pcl = pclObserve(cloud, T, obs, leaf);
    pcl_s->push_back(seconds(t0, Clock::now()));
  }
  return o;
}

/// Adds view v's noise-free agreement of `seen` with V's row `baked` to *row, classifying each
/// cell on which they differ. `tg`: the bundle's targets (x, y, z, _ per cell).
void addAgreement(const Bundle& b, int64_t v, const std::vector<int32_t>& baked,
                  const std::vector<int32_t>& seen, const float* tg,
                  const std::vector<uint8_t>& border, WorldRow* row) {
  std::vector<int32_t> both, v_only, seen_only;
  std::set_intersection(baked.begin(), baked.end(), seen.begin(), seen.end(),
                        std::back_inserter(both));
  std::set_difference(baked.begin(), baked.end(), seen.begin(), seen.end(),
                      std::back_inserter(v_only));
  std::set_difference(seen.begin(), seen.end(), baked.begin(), baked.end(),
                      std::back_inserter(seen_only));
  row->v_cells += static_cast<int64_t>(baked.size());
  row->seen_cells += static_cast<int64_t>(seen.size());
  row->both += static_cast<int64_t>(both.size());
  for (const int32_t c : v_only)
    ++row->v_only[classify(b, v, {tg[4 * c], tg[4 * c + 1], tg[4 * c + 2]})];
  for (const int32_t c : seen_only) {
    const Why w = classify(b, v, {tg[4 * c], tg[4 * c + 1], tg[4 * c + 2]});
    ++row->seen_only[w];
    if (w == kEdgeOn && border[static_cast<size_t>(c)]) ++row->seen_only_edge_on_border;
    if (w == kEdgeOn) {
      const Eigen::Vector3d cc = b.cameraPose(v).translation();
      const Eigen::Vector3d p(tg[4 * c], tg[4 * c + 1], tg[4 * c + 2]);
      if (std::asin((cc.z() - p.z()) / (cc - p).norm()) < 5.0 * M_PI / 180)
        ++row->seen_only_below_5deg;
    }
  }
}

/// Adds the agreement of a noisy frame's `seen` cells with V's row `baked` to *row.
void addNoisyAgreement(const std::vector<int32_t>& baked, const std::vector<int32_t>& seen,
                       WorldRow* row) {
  std::vector<int32_t> nb;
  std::set_intersection(baked.begin(), baked.end(), seen.begin(), seen.end(),
                        std::back_inserter(nb));
  row->noisy_v_cells += static_cast<int64_t>(baked.size());
  row->noisy_seen += static_cast<int64_t>(seen.size());
  row->noisy_both += static_cast<int64_t>(nb.size());
}

WorldRow benchWorld(const std::string& world_path, const fs::path& out, int runs, int views) {
  WorldRow row;
  row.name = fs::path(world_path).stem().string();
  const World world = loadWorld(world_path);
  const MapResult m = buildMap(world, MapOptions{});
  const fs::path dir = out / row.name;
  fs::create_directories(dir);
  writeOctoMap(*m.tree, dir / "map.bt", true);
  const VoxelMap vm = VoxelMap::fromOcTree(*m.tree);
  const fs::path sem_path = fs::path(VANTAGE_SOURCE_DIR) / "maps/semantics.yaml";
  const Semantics sem = config::readSemantics(sem_path.string());
  BakeOptions bo;
  const BakeResult br = bake(vm, sem, bo);
  writeBundle(dir / "bundle", br, bo,
              bundle::provenanceFor(dir / "map.bt", sem_path, {"bench_sensor"}, "bench"), true);
  const Bundle b = Bundle::load(dir / "bundle");
  row.cells = b.cells();
  bakeRates(vm, br, bo, &row);

  const PackedRows vis = b.visibility();
  const std::vector<int64_t> chosen = chooseViews(b, vis, views);
  row.views = static_cast<int64_t>(chosen.size());
  const DepthRenderer renderer(world);
  const CloudObserver obs(b);
  const auto& cam = b.manifest.camera.camera;
  RenderOptions noisy;
  noisy.noise.model = NoiseModel::kNguyen2012;
  noisy.noise.quantization.enabled = true;
  std::vector<double> one_core, all_cores, observe_s, pcl_s;
  const float* tg = b.targets.as<float>();
  const std::vector<uint8_t> border = borderCells(b);
  for (size_t k = 0; k < chosen.size(); ++k) {
    const int64_t v = chosen[k];
    const Eigen::Isometry3d T = b.cameraPose(v);
    const RenderedFrame f = timeRender(renderer, cam, T, runs, &one_core, &all_cores);
    const Observation o = timeObserve(obs, f.cloud, T, runs, b.resolution_m, &observe_s, &pcl_s);
    const std::vector<int32_t> baked = vis.row(v);
    addAgreement(b, v, baked, o.seen_cells, tg, border, &row);
    noisy.noise.seed = static_cast<uint64_t>(k + 1);
    const Observation on = obs.observe(renderer.render(cam, T, noisy).cloud, T, {});
    addNoisyAgreement(baked, on.seen_cells, &row);
    std::cerr << "\r[bench_sensor] " << row.name << ": view " << k + 1 << "/" << chosen.size()
              << std::flush;
  }
  std::cerr << "\n";
  row.render_ms_1core = 1000 * median(one_core);
  row.render_ms_all = 1000 * median(all_cores);
  row.rays_per_s_1core = cam.width_px * cam.height_px / median(one_core);
  row.observe_ms = 1000 * median(observe_s);
  row.pcl_ms = 1000 * median(pcl_s);
  row.jaccard_none = static_cast<double>(row.both) / (row.v_cells + row.seen_cells - row.both);
  row.jaccard_noisy =
      static_cast<double>(row.noisy_both) / (row.noisy_v_cells + row.noisy_seen - row.noisy_both);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5, views = 60;
  fs::path out = "out/bench_sensor";
  std::vector<std::string> worlds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--views" && i + 1 < argc)
      views = std::max(1, std::atoi(argv[++i]));
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a.rfind("--", 0) == 0) {
      std::cerr << "usage: bench_sensor [--runs 5] [--views 60] [--out DIR] WORLD...\n";
      return 2;
    } else
      worlds.push_back(a);
  }
  try {
    fs::create_directories(out);
    noiseCheck(out);
    if (worlds.empty()) return 0;
    std::ostringstream md;
    md << "| world | cells | views | render 1 core ms | render all cores ms | render Mrays/s "
          "(1 core) | bake Embree occlusion Mrays/s/core | bake Embree pixel Mrays/s/core | "
          "observe ms | PCL VoxelGrid + lookup ms | ratio | Jaccard V vs noise-free | Jaccard V "
          "vs nguyen2012 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ostringstream why;
    why << "| world | cells in V only: edge-on / partly in view / occluding edge | cells observed "
           "only: edge-on (of which on a container border; below 5°) / partly in view / occluding "
           "edge "
           "|\n|---|---|---|\n";
    for (const auto& w : worlds) {
      const WorldRow r = benchWorld(w, out, runs, views);
      md << std::fixed << "| " << r.name << " | " << r.cells << " | " << r.views << " | "
         << std::setprecision(1) << r.render_ms_1core << " | " << r.render_ms_all << " | "
         << std::setprecision(1) << r.rays_per_s_1core / 1e6 << " | "
         << r.bake_embree_rays_per_s / 1e6 << " | " << r.bake_pixel_rays_per_s / 1e6 << " | "
         << std::setprecision(2) << r.observe_ms << " | " << r.pcl_ms << " | "
         << std::setprecision(1) << r.pcl_ms / r.observe_ms << "× | " << std::setprecision(3)
         << r.jaccard_none << " | " << r.jaccard_noisy << " |\n";
      why << "| " << r.name << " | " << r.v_only[0] << " / " << r.v_only[1] << " / " << r.v_only[2]
          << " of " << r.v_cells << " | " << r.seen_only[0] << " (" << r.seen_only_edge_on_border
          << "; " << r.seen_only_below_5deg << ") / " << r.seen_only[1] << " / " << r.seen_only[2]
          << " of " << r.seen_cells << " |\n";
    }
    md << "\n" << why.str();
    std::ofstream(out / "sensor.md") << md.str();
    std::cout << "## Rendering, observe() and agreement with V\n\n"
              << md.str() << "\n(runs " << runs << ", up to " << views
              << " views per world; medians)\n";
  } catch (const Error& e) {
    std::cerr << "bench_sensor: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
