#include "vantage/precompute/map_builder.h"

#include <octomap/OcTree.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <queue>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/grid2d.h"
#include "vantage/kernels/dda.h"
#include "vantage/precompute/ray_scene.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

namespace {

// Hits are pushed this far along the ray so the occupied voxel is the one behind the surface.
constexpr double kHitEpsilon_m = 1e-4;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A reproducible hash → [0, 1).
double unitHash(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
  x ^= x >> 33;
  x *= 0xFF51AFD7ED558CCDull;
  x ^= x >> 33;
  x *= 0xC4CEB9FE1A85EC53ull;
  x ^= x >> 33;
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

/// Unit directions of a spherical scan: rings of constant elevation `step` apart, each with
/// azimuths about `step` apart on the sphere; the pattern is rotated by `phase` ∈ [0, 1)².
void scanDirections(double step_rad, double phase_el, double phase_az, std::vector<float>* dirs) {
  dirs->clear();
  const int rings = static_cast<int>(std::ceil(M_PI / step_rad));
  for (int r = 0; r < rings; ++r) {
    const double el = -M_PI / 2 + (r + phase_el) * (M_PI / rings);
    const double c = std::cos(el);
    const int n = std::max(1, static_cast<int>(std::lround(2 * M_PI * c / step_rad)));
    for (int a = 0; a < n; ++a) {
      const double az = (a + phase_az) * (2 * M_PI / n);
      dirs->push_back(static_cast<float>(c * std::cos(az)));
      dirs->push_back(static_cast<float>(c * std::sin(az)));
      dirs->push_back(static_cast<float>(std::sin(el)));
    }
  }
}

struct Column {
  bool has_floor = false;
  double floor_top_m = 0;
  bool blocked = false;
};

struct ScanOrigin {
  double x, y, z;
};

/// The mapping robot's floor (phase 2), as the steps that derive it fill it in; cells are 2D and
/// row-major (x fastest).
struct FloorPlan {
  std::vector<Column> cols;
  std::vector<uint8_t> navigable;    ///< standable and clear of obstacles by the robot radius
  std::vector<int32_t> region;       ///< connected navigable region per cell, -1 where none
  std::vector<int64_t> region_size;  ///< cells per region
  std::vector<char> keep;            ///< regions the scans cover
  std::vector<size_t> seed_cells;    ///< cells of the start poses and extra seeds, in order
};

/// Each column's floor (its highest surface below floor_max_height_m) and whether a surface
/// between body_min_height_m and the highest sensor blocks the robot standing there.
std::vector<Column> floorColumns(const std::vector<uint8_t>& surface,
                                 const kernels::GridGeometry& g, const MapOptions& opt) {
  const double res = opt.resolution_m;
  const int nx = g.size[0], ny = g.size[1], nz = g.size[2];
  const double body_max_m =
      *std::max_element(opt.sensor_heights_m.begin(), opt.sensor_heights_m.end()) + 0.10;
  std::vector<Column> cols(static_cast<size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      Column& c = cols[static_cast<size_t>(j) * nx + i];
      for (int k = 0; k < nz; ++k) {
        if (!surface[static_cast<size_t>(g.index(i, j, k))]) continue;
        const double top = g.origin_m[2] + (k + 1) * res;
        if (top <= opt.floor_max_height_m + 1e-9) {
          c.has_floor = true;
          c.floor_top_m = top;
        } else {
          break;
        }
      }
      if (!c.has_floor) continue;
      for (int k = 0; k < nz; ++k) {
        const double bottom = g.origin_m[2] + k * res;
        if (bottom < c.floor_top_m + opt.body_min_height_m - 1e-9) continue;
        if (bottom >= c.floor_top_m + body_max_m) break;
        if (surface[static_cast<size_t>(g.index(i, j, k))]) {
          c.blocked = true;
          break;
        }
      }
    }
  return cols;
}

/// The cells the robot can stand on, eroded by its radius, with the grid's border cleared.
std::vector<uint8_t> navigableCells(const std::vector<Column>& cols, const kernels::GridGeometry& g,
                                    const MapOptions& opt) {
  const double res = opt.resolution_m;
  const int nx = g.size[0], ny = g.size[1];
  std::vector<uint8_t> standable(cols.size());
  for (size_t c = 0; c < cols.size(); ++c) standable[c] = cols[c].has_floor && !cols[c].blocked;
  std::vector<uint8_t> navigable = erodeByDisk(standable, nx, ny, res, opt.robot_radius_m);
  for (int i = 0; i < nx; ++i) navigable[i] = navigable[static_cast<size_t>(ny - 1) * nx + i] = 0;
  for (int j = 0; j < ny; ++j)
    navigable[static_cast<size_t>(j) * nx] = navigable[static_cast<size_t>(j) * nx + nx - 1] = 0;
  return navigable;
}

/// Labels the connected regions (8-neighbourhood) of plan->navigable into plan->region and
/// plan->region_size.
void labelRegions(const kernels::GridGeometry& g, FloorPlan* plan) {
  const int nx = g.size[0], ny = g.size[1];
  const std::vector<uint8_t>& navigable = plan->navigable;
  std::vector<int32_t>& region = plan->region;
  std::vector<int64_t>& region_size = plan->region_size;
  region.assign(plan->cols.size(), -1);
  for (size_t s = 0; s < plan->cols.size(); ++s) {
    if (!navigable[s] || region[s] >= 0) continue;
    const auto id = static_cast<int32_t>(region_size.size());
    int64_t n = 0;
    std::queue<size_t> q;
    q.push(s);
    region[s] = id;
    while (!q.empty()) {
      const size_t c = q.front();
      q.pop();
      ++n;
      const int ci = static_cast<int>(c % nx), cj = static_cast<int>(c / nx);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = ci + di, b = cj + dj;
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          const size_t m = static_cast<size_t>(b) * nx + a;
          if (navigable[m] && region[m] < 0) {
            region[m] = id;
            q.push(m);
          }
        }
    }
    region_size.push_back(n);
  }
}

/// Marks in plan->keep the regions of the start poses and extra seeds (else the largest) and
/// records their cells in plan->seed_cells. @throws Error for a seed off the navigable floor.
void keepSeededRegions(const World& world, const MapOptions& opt, const kernels::GridGeometry& g,
                       FloorPlan* plan) {
  const int nx = g.size[0], ny = g.size[1];
  std::vector<char>& keep = plan->keep;
  keep.assign(plan->region_size.size(), 0);
  std::vector<std::pair<std::string, Pose2>> seeds(world.start_poses.begin(),
                                                   world.start_poses.end());
  for (size_t s = 0; s < opt.extra_seeds.size(); ++s)
    seeds.emplace_back("seed " + std::to_string(s + 1), opt.extra_seeds[s]);
  for (const auto& [name, p] : seeds) {
    const int i = g.cellOf(0, p.x_m), j = g.cellOf(1, p.y_m);
    const size_t c = static_cast<size_t>(j) * nx + i;
    if (i < 0 || j < 0 || i >= nx || j >= ny || !plan->navigable[c]) {
      std::ostringstream m;
      m << world.source.string() << ": start pose " << name << " (" << p.x_m << ", " << p.y_m
        << ") is not navigable: off the map, without floor, or within robot_radius_m ("
        << opt.robot_radius_m << " m) of an obstacle; move it into free floor";
      throw Error(m.str());
    }
    keep[plan->region[c]] = 1;
    plan->seed_cells.push_back(c);
  }
  if (seeds.empty())
    keep[std::max_element(plan->region_size.begin(), plan->region_size.end()) -
         plan->region_size.begin()] = 1;
}

/// The scan origins: the seed cells, a stride grid over the kept regions and one cell of each
/// kept region the grid missed, each at every sensor height. Fills the navigable and scan stats.
std::vector<ScanOrigin> scanOrigins(const MapOptions& opt, const kernels::GridGeometry& g,
                                    const FloorPlan& plan, MapBuildStats* st) {
  const double res = opt.resolution_m;
  const int nx = g.size[0];
  const std::vector<int32_t>& region = plan.region;
  const std::vector<char>& keep = plan.keep;
  const int stride = std::max(1, static_cast<int>(std::lround(opt.scan_stride_m / res)));
  std::vector<size_t> positions = plan.seed_cells;
  std::vector<char> region_has_scan(plan.region_size.size(), 0);
  for (size_t c : plan.seed_cells) region_has_scan[region[c]] = 1;
  for (size_t c = 0; c < plan.cols.size(); ++c) {
    if (region[c] < 0 || !keep[region[c]]) continue;
    ++st->navigable_cells;
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    if (i % stride == stride / 2 && j % stride == stride / 2) {
      positions.push_back(c);
      region_has_scan[region[c]] = 1;
    }
  }
  for (size_t c = 0; c < plan.cols.size(); ++c)  // narrow regions the stride grid missed
    if (region[c] >= 0 && keep[region[c]] && !region_has_scan[region[c]]) {
      positions.push_back(c);
      region_has_scan[region[c]] = 1;
    }
  std::vector<ScanOrigin> origins;
  for (size_t c : positions) {
    const int i = static_cast<int>(c % nx), j = static_cast<int>(c / nx);
    for (double h : opt.sensor_heights_m)
      origins.push_back({g.centreOf(0, i), g.centreOf(1, j), plan.cols[c].floor_top_m + h});
  }
  st->scan_positions = static_cast<int64_t>(positions.size());
  st->scans = static_cast<int64_t>(origins.size());
  return origins;
}

/// Phase 2: the navigable floor and the scan origins on it (see the steps above).
/// @throws Error when there is no navigable floor or a seed is not on it.
std::vector<ScanOrigin> navigableScanOrigins(const World& world, const MapOptions& opt,
                                             const kernels::GridGeometry& g,
                                             const std::vector<uint8_t>& surface,
                                             MapBuildStats* st) {
  FloorPlan plan;
  plan.cols = floorColumns(surface, g, opt);
  plan.navigable = navigableCells(plan.cols, g, opt);

  // Connected regions (8-neighbourhood); keep those of the start poses, else the largest.
  labelRegions(g, &plan);
  if (plan.region_size.empty())
    throw Error(world.source.string() + ": no navigable floor found (a floor below " +
                std::to_string(opt.floor_max_height_m) + " m with " +
                std::to_string(opt.robot_radius_m) + " m clearance); does the world have a floor?");
  keepSeededRegions(world, opt, g, &plan);
  return scanOrigins(opt, g, plan, st);
}

/// The world's triangles plus its infinite planes, clipped to the grid's xy extent.
TriangleMesh sceneMesh(const World& world, const kernels::GridGeometry& g) {
  const double res = g.resolution_m;
  const int nx = g.size[0], ny = g.size[1];
  TriangleMesh scene_mesh = world.mesh;
  if (!world.planes.empty()) {  // infinite planes, clipped to the grid
    const double x0 = g.origin_m[0], y0 = g.origin_m[1];
    const double x1 = x0 + nx * res, y1 = y0 + ny * res;
    for (const auto& p : world.planes) {
      const auto base = static_cast<uint32_t>(scene_mesh.vertices.size());
      const auto z = static_cast<float>(p.z_m);
      scene_mesh.vertices.push_back({static_cast<float>(x0), static_cast<float>(y0), z});
      scene_mesh.vertices.push_back({static_cast<float>(x1), static_cast<float>(y0), z});
      scene_mesh.vertices.push_back({static_cast<float>(x1), static_cast<float>(y1), z});
      scene_mesh.vertices.push_back({static_cast<float>(x0), static_cast<float>(y1), z});
      scene_mesh.triangles.push_back({base, base + 1, base + 2});
      scene_mesh.triangles.push_back({base, base + 2, base + 3});
    }
  }
  return scene_mesh;
}

/// What the scans of phase 3 share: the scene, the origins, the ray pattern and the counters.
struct ScanJob {
  const kernels::GridGeometry& g;
  const MapOptions& opt;
  const std::vector<ScanOrigin>& origins;
  const RayScene& scene;
  const ProgressFn& progress;
  const int64_t scans;    ///< origins.size(), the progress denominator
  const double step_rad;  ///< angular step of the scan pattern
  const float max_range;  ///< opt.max_range_m
  std::atomic<int64_t> rays{0}, hits{0}, done{0};
  std::mutex progress_mutex{};

  /// Casts scan s: its ray directions, origins and closest hits (+inf for none). @return rays.
  size_t castRays(size_t s, std::vector<float>* dirs, std::vector<float>* orig,
                  std::vector<float>* t_hit) {
    scanDirections(step_rad, unitHash(opt.seed, 2 * s), unitHash(opt.seed, 2 * s + 1), dirs);
    const size_t n = dirs->size() / 3;
    orig->resize(3 * n);
    for (size_t r = 0; r < n; ++r) {
      (*orig)[3 * r] = static_cast<float>(origins[s].x);
      (*orig)[3 * r + 1] = static_cast<float>(origins[s].y);
      (*orig)[3 * r + 2] = static_cast<float>(origins[s].z);
    }
    t_hit->resize(n);
    // Rays are cast to 1.5× max range so that long returns still clear space up to max range.
    scene.intersect(orig->data(), dirs->data(), static_cast<int>(n), max_range * 1.5f,
                    t_hit->data());
    rays += static_cast<int64_t>(n);
    return n;
  }

  /// Counts one finished scan and reports progress every 2 % of the scans and at the end.
  void tick() {
    const int64_t d = ++done;
    if (progress && (d % std::max<int64_t>(1, scans / 50) == 0 || d == scans)) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress("scan", static_cast<double>(d) / static_cast<double>(scans));
    }
  }
};

/// Dense insertion: every scan in parallel, free space carved along each ray with a 3D DDA and
/// the voxel behind each hit within max range set occupied.
void insertScansDense(ScanJob& job, VoxelMap* voxels) {
  const kernels::GridGeometry& g = job.g;
  const std::vector<ScanOrigin>& origins = job.origins;
  const float max_range = job.max_range;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, origins.size(), 1),
      [&](const tbb::blocked_range<size_t>& range) {
        std::vector<float> dirs, orig, t_hit;
        int64_t local_hits = 0;
        for (size_t s = range.begin(); s != range.end(); ++s) {
          const size_t n = job.castRays(s, &dirs, &orig, &t_hit);
          const double o[3] = {origins[s].x, origins[s].y, origins[s].z};
          for (size_t r = 0; r < n; ++r) {
            if (!std::isfinite(t_hit[r])) continue;  // no return: a real sensor learns nothing
            const double d[3] = {dirs[3 * r], dirs[3 * r + 1], dirs[3 * r + 2]};
            const bool in_range = t_hit[r] <= max_range;
            const double t = in_range ? t_hit[r] + kHitEpsilon_m : max_range;
            const double end[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
            kernels::walkSegment(g, o, end, !in_range, [&](int32_t, int32_t, int32_t, int64_t idx) {
              voxels->setFree(idx);
              return true;
            });
            if (!in_range) continue;
            ++local_hits;
            const int32_t i = g.cellOf(0, end[0]), j = g.cellOf(1, end[1]), k = g.cellOf(2, end[2]);
            if (g.contains(i, j, k)) voxels->setOccupied(g.index(i, j, k));
          }
          job.tick();
        }
        job.hits += local_hits;
      });
}

/// Baseline insertion: each scan's hits as a point cloud into OcTree::insertPointCloud, in order.
void insertScansOctomap(ScanJob& job, octomap::OcTree* tree) {
  const std::vector<ScanOrigin>& origins = job.origins;
  const float max_range = job.max_range;
  std::vector<float> dirs, orig, t_hit;
  for (size_t s = 0; s < origins.size(); ++s) {
    const size_t n = job.castRays(s, &dirs, &orig, &t_hit);
    octomap::Pointcloud cloud;
    cloud.reserve(n);
    for (size_t r = 0; r < n; ++r) {
      if (!std::isfinite(t_hit[r])) continue;
      const double t = t_hit[r] + kHitEpsilon_m;
      if (t_hit[r] <= max_range) ++job.hits;
      cloud.push_back(static_cast<float>(origins[s].x + t * dirs[3 * r]),
                      static_cast<float>(origins[s].y + t * dirs[3 * r + 1]),
                      static_cast<float>(origins[s].z + t * dirs[3 * r + 2]));
    }
    tree->insertPointCloud(cloud, octomap::point3d(origins[s].x, origins[s].y, origins[s].z),
                           job.opt.max_range_m, true, false);
    job.tick();
  }
}

/// The surface voxels the scans saw: occupied in the dense grid ("dense") or in the tree.
int64_t observedSurfaceVoxels(const std::vector<uint8_t>& surface, const kernels::GridGeometry& g,
                              const MapOptions& opt, const VoxelMap& voxels,
                              const octomap::OcTree& tree) {
  const int nx = g.size[0], ny = g.size[1], nz = g.size[2];
  int64_t observed = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const size_t idx = static_cast<size_t>(g.index(i, j, k));
        if (!surface[idx]) continue;
        if (opt.insertion == "dense") {
          observed += voxels.occupied(static_cast<int64_t>(idx)) ? 1 : 0;
        } else {
          const octomap::OcTreeNode* node =
              tree.search(g.centreOf(0, i), g.centreOf(1, j), g.centreOf(2, k));
          observed += (node && tree.isNodeOccupied(node)) ? 1 : 0;
        }
      }
  return observed;
}

}  // namespace

MapResult::MapResult() = default;
MapResult::MapResult(MapResult&&) noexcept = default;
MapResult::~MapResult() = default;

bool MapOptions::isValid(std::string* error) const {
  std::ostringstream e;
  if (!(resolution_m >= 0.005 && resolution_m <= 1.0))
    e << "resolution_m must be in [0.005, 1.0] m, got " << resolution_m;
  else if (!(scan_stride_m >= resolution_m && scan_stride_m <= 100))
    e << "scan_stride_m must be in [resolution_m (" << resolution_m << "), 100] m, got "
      << scan_stride_m;
  else if (sensor_heights_m.empty() || sensor_heights_m.size() > 16)
    e << "sensor_heights_m needs 1 to 16 heights, got " << sensor_heights_m.size();
  else if (std::any_of(sensor_heights_m.begin(), sensor_heights_m.end(),
                       [](double h) { return !(h > 0 && h < 5); }))
    e << "every sensor height must be in (0, 5) m";
  else if (!(angular_step_deg >= 0.05 && angular_step_deg <= 10))
    e << "angular_step_deg must be in [0.05, 10], got " << angular_step_deg;
  else if (!(max_range_m > resolution_m && max_range_m <= 100))
    e << "max_range_m must be in (resolution_m, 100] m, got " << max_range_m;
  else if (!(robot_radius_m >= 0 && robot_radius_m <= 2))
    e << "robot_radius_m must be in [0, 2] m, got " << robot_radius_m;
  else if (!(body_min_height_m >= 0 && body_min_height_m < 1))
    e << "body_min_height_m must be in [0, 1) m, got " << body_min_height_m;
  else if (!(margin_m >= 0 && margin_m <= 10))
    e << "margin_m must be in [0, 10] m, got " << margin_m;
  else if (insertion != "dense" && insertion != "octomap")
    e << "insertion must be 'dense' or 'octomap', got '" << insertion << "'";
  if (error) *error = e.str();
  return e.str().empty();
}

MapResult buildMap(const World& world, const MapOptions& opt, const ProgressFn& progress) {
  std::string why;
  if (!opt.isValid(&why)) throw Error("invalid map options: " + why);
  if (world.mesh.triangles.empty())
    throw Error(world.source.string() + ": the world has no triangles to map");
  auto report = [&](std::string_view phase, double f) {
    if (progress) progress(phase, f);
  };
  MapResult result;
  MapBuildStats& st = result.stats;
  const double res = opt.resolution_m;
  const kernels::GridGeometry g = gridForWorld(world, res, opt.margin_m);
  st.grid = g;

  // 1. What the world's surfaces touch: the mapping robot's idea of where it can stand.
  auto t0 = std::chrono::steady_clock::now();
  report("voxelize", 0);
  const std::vector<uint8_t> surface = voxelizeSurfaces(world, g);
  st.surface_voxels = std::count(surface.begin(), surface.end(), 1);
  st.seconds_voxelize = secondsSince(t0);

  // 2. Navigable floor: a floor below floor_max_height_m, nothing between body_min and the
  //    highest sensor, and no such obstacle within the robot radius.
  t0 = std::chrono::steady_clock::now();
  report("navigable", 0);
  const std::vector<ScanOrigin> origins = navigableScanOrigins(world, opt, g, surface, &st);
  st.seconds_navigable = secondsSince(t0);

  // 3. Scans: Embree closest hits, then free space along each ray and the hit voxel occupied.
  t0 = std::chrono::steady_clock::now();
  report("scan", 0);
  TriangleMesh scene_mesh = sceneMesh(world, g);
  const RayScene scene(scene_mesh);
  const double step_rad = opt.angular_step_deg * M_PI / 180.0;
  const auto max_range = static_cast<float>(opt.max_range_m);
  ScanJob job{g, opt, origins, scene, progress, st.scans, step_rad, max_range};

  std::unique_ptr<octomap::OcTree> tree;
  VoxelMap voxels;
  if (opt.insertion == "dense") {
    voxels = VoxelMap(g);
    insertScansDense(job, &voxels);
    st.seconds_scan = secondsSince(t0);
    // 4. The OcTree, straight from the bits (see VoxelMap::toOcTree).
    t0 = std::chrono::steady_clock::now();
    report("octree", 0);
    tree = voxels.toOcTree();
  } else {
    // Baseline: what a ROS mapping node does with each scan.
    tree = std::make_unique<octomap::OcTree>(res);
    insertScansOctomap(job, tree.get());
    st.seconds_scan = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    tree->updateInnerOccupancy();
    tree->prune();
  }
  st.seconds_octree = secondsSince(t0);
  st.rays = job.rays;
  st.ray_hits = job.hits;
  // How much of the true surface the scans saw (a dense-grid lookup of the finished tree).
  st.observed_surface_voxels = observedSurfaceVoxels(surface, g, opt, voxels, *tree);
  result.tree = std::move(tree);
  return result;
}

}  // namespace vantage
