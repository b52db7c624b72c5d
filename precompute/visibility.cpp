// Which container cells each viewpoint sees (paper §4.1), three ways behind one function:
//   embree        target-centric: one occlusion ray per (position, cell) pair within range, shared
//                 by every orientation, after the cheap frustum test per orientation;
//   embree-pixel  pixel-centric: the frustum's pixel rays, marking the container cells they hit
//                 on their top faces (what the sensor does);
//   reference     target-centric with OctoMap's own castRay: plain and slow, for tests and as
//                 the benchmark baseline;
//   cpu-dda       target-centric with the kernels' 3D DDA over a brick-packed bit grid, through
//                 the dense pipeline (densebake/) on the CPU;
//   cuda          the same pipeline and kernels on an NVIDIA GPU.
#include <octomap/OcTree.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numeric>

#include "vantage/error.h"
#include "vantage/precompute/bake.h"
#include "vantage/kernels/visibility.h"
#include "vantage/precompute/ray_scene.h"

namespace vantage {

namespace {

// Occlusion rays stop this far before the target's top face, so that face does not block them.
constexpr double kTargetEpsilon_m = 1e-3;

struct ContainerBox {
  int64_t first, count;
  double min_x, min_y, max_x, max_y;
};

std::vector<ContainerBox> containerBoxes(const Targets& t) {
  std::vector<ContainerBox> boxes;
  for (size_t n = 0; n < t.points.size(); ++n) {
    if (boxes.empty() || t.container[n] != t.container[boxes.back().first]) {
      boxes.push_back({static_cast<int64_t>(n), 0, 1e300, 1e300, -1e300, -1e300});
    }
    auto& b = boxes.back();
    ++b.count;
    b.min_x = std::min<double>(b.min_x, t.points[n][0]);
    b.max_x = std::max<double>(b.max_x, t.points[n][0]);
    b.min_y = std::min<double>(b.min_y, t.points[n][1]);
    b.max_y = std::max<double>(b.max_y, t.points[n][1]);
  }
  return boxes;
}

}  // namespace

QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  // One byte per voxel, padded by a layer of "outside" (unknown) on every side.
  const int px = g.size[0] + 2, py = g.size[1] + 2, pz = g.size[2] + 2;
  std::vector<uint8_t> block(static_cast<size_t>(px) * py * pz, unknown_occludes ? 1 : 0);
  auto at = [&](int i, int j, int k) -> size_t { return (static_cast<size_t>(k) * py + j) * px + i; };
  tbb::parallel_for(0, g.size[2], [&](int k) {
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int64_t idx = g.index(i, j, k);
        block[at(i + 1, j + 1, k + 1)] = map.occupied(idx) || (unknown_occludes && !map.free(idx));
      }
  });
  // Planes of every axis are independent: extract and merge each in parallel, then concatenate.
  struct Plane {
    int a, p;
  };
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a)
    for (int p = 0; p <= g.size[a]; ++p) planes.push_back({a, p});
  std::vector<QuadMesh> parts(planes.size());
  tbb::parallel_for(size_t{0}, planes.size(), [&](size_t n) {
    const int a = planes[n].a, p = planes[n].p;
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    const int nu = g.size[u], nw = g.size[w];
    std::vector<uint8_t> mask(static_cast<size_t>(nu) * nw);
    QuadMesh& mesh = parts[n];
    const double plane = g.origin_m[a] + p * r;
    for (int side = 0; side < 2; ++side) {
      // side 0: the +a face of voxel p-1; side 1: the -a face of voxel p (padded indices +1).
      for (int cw = 0; cw < nw; ++cw)
        for (int cu = 0; cu < nu; ++cu) {
          int lo[3], hi[3];
          lo[a] = p;
          hi[a] = p + 1;
          lo[u] = hi[u] = cu + 1;
          lo[w] = hi[w] = cw + 1;
          const bool bl = block[at(lo[0], lo[1], lo[2])], bh = block[at(hi[0], hi[1], hi[2])];
          mask[static_cast<size_t>(cw) * nu + cu] = side == 0 ? (bl && !bh) : (bh && !bl);
        }
      // Greedy merge of coplanar faces into rectangles: fewer, larger quads for Embree.
      for (int cw = 0; cw < nw; ++cw)
        for (int cu = 0; cu < nu; ++cu) {
          if (!mask[static_cast<size_t>(cw) * nu + cu]) continue;
          int du = 1;
          while (cu + du < nu && mask[static_cast<size_t>(cw) * nu + cu + du]) ++du;
          int dw = 1;
          for (bool full = true; cw + dw < nw && full; dw += full ? 1 : 0)
            for (int x = 0; x < du; ++x)
              if (!mask[static_cast<size_t>(cw + dw) * nu + cu + x]) {
                full = false;
                break;
              }
          for (int y = 0; y < dw; ++y)
            for (int x = 0; x < du; ++x) mask[static_cast<size_t>(cw + y) * nu + cu + x] = 0;
          const double u0 = g.origin_m[u] + cu * r, u1 = u0 + du * r;
          const double w0 = g.origin_m[w] + cw * r, w1 = w0 + dw * r;
          const auto base = static_cast<uint32_t>(mesh.vertices.size());
          const double corners[4][2] = {{u0, w0}, {u1, w0}, {u1, w1}, {u0, w1}};
          for (const auto& c : corners) {
            std::array<float, 3> v{};
            v[a] = static_cast<float>(plane);
            v[u] = static_cast<float>(c[0]);
            v[w] = static_cast<float>(c[1]);
            mesh.vertices.push_back(v);
          }
          if (side == 0)
            mesh.quads.push_back({base, base + 1, base + 2, base + 3});
          else
            mesh.quads.push_back({base, base + 3, base + 2, base + 1});
        }
    }
  });
  QuadMesh mesh;
  for (const auto& part : parts) {
    const auto base = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const auto& q : part.quads) mesh.quads.push_back({base + q[0], base + q[1], base + q[2], base + q[3]});
  }
  return mesh;
}

densebake::Problem denseProblem(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& opt, const std::vector<int64_t>& positions) {
  const auto& g = map.grid();
  densebake::Problem p;
  p.grid = g;
  for (int a = 0; a < 3; ++a)
    p.grid.size[a] = (g.size[a] + kernels::kBrickVoxels - 1) / kernels::kBrickVoxels * kernels::kBrickVoxels;
  const kernels::OccupancyGridView shape{p.grid, nullptr, nullptr, opt.unknown_occludes};
  const kernels::GridGeometry bricks = shape.bricks();
  p.occupied.assign(static_cast<size_t>(bricks.voxelCount()), 0);
  p.unknown.assign(static_cast<size_t>(bricks.voxelCount()), 0);
  // Brick words, a brick row at a time; voxels of the padding are unknown (like outside the map).
  tbb::parallel_for(0, bricks.size[2] * bricks.size[1], [&](int row) {
    const int bk = row / bricks.size[1], bj = row % bricks.size[1];
    for (int bi = 0; bi < bricks.size[0]; ++bi) {
      uint64_t occ = 0, unk = 0;
      for (int lk = 0; lk < 4; ++lk)
        for (int lj = 0; lj < 4; ++lj)
          for (int li = 0; li < 4; ++li) {
            const int i = bi * 4 + li, j = bj * 4 + lj, k = bk * 4 + lk;
            const uint64_t bit = uint64_t{1} << kernels::OccupancyGridView::bitOf(i, j, k);
            if (!g.contains(i, j, k)) {
              unk |= bit;
              continue;
            }
            const auto state = map.state(g.index(i, j, k));
            if (state == VoxelMap::State::kOccupied) occ |= bit;
            else if (state == VoxelMap::State::kUnknown) unk |= bit;
          }
      const int64_t b = bricks.index(bi, bj, bk);
      p.occupied[static_cast<size_t>(b)] = occ;
      p.unknown[static_cast<size_t>(b)] = unk;
    }
  });
  p.unknown_occludes = opt.unknown_occludes;
  p.camera = opt.camera;
  for (int o = 0; o < vps.orientations(); ++o)
    p.axes.push_back(kernels::cameraAxes(vps.yaw_rad[o], opt.camera_pitch_down_deg * M_PI / 180.0 + vps.tilt_rad[o]));
  p.sin_incidence = std::sin(opt.min_incidence_deg * M_PI / 180.0);
  p.target_epsilon_m = kTargetEpsilon_m;
  const float z = static_cast<float>(opt.floor() + opt.camera_height_m);
  if (positions.empty())
    for (const auto& xy : vps.positions) p.cameras.push_back({xy[0], xy[1], z});
  else
    for (int64_t q : positions) p.cameras.push_back({vps.positions[q][0], vps.positions[q][1], z});
  p.targets = targets.points;
  for (const auto& b : containerBoxes(targets))
    p.boxes.push_back({b.first, b.count, static_cast<float>(b.min_x), static_cast<float>(b.min_y),
                       static_cast<float>(b.max_x), static_cast<float>(b.max_y)});
  return p;
}

namespace {

/// cpu-dda and cuda: the dense pipeline over the positions in `work` (rows of the others empty).
Visibility denseVisibility(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                           const BakeOptions& opt, const std::vector<int64_t>& work,
                           VisibilityStats* stats, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const densebake::Problem p = denseProblem(map, targets, vps, opt, work);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  densebake::RunOptions run;
  run.device = opt.backend == "cuda" ? densebake::Device::kCuda : densebake::Device::kCpu;
  run.memory_budget_bytes = static_cast<size_t>(opt.device_memory_mb * 1024.0 * 1024.0);
  if (progress) run.progress = [&](double f) { progress("visibility", f); };
  densebake::RunStats st;
  densebake::Csr csr = densebake::computeVisibility(p, run, &st);
  const int O = vps.orientations();
  Visibility vis;
  if (work.size() == vps.positions.size() && std::is_sorted(work.begin(), work.end())) {
    vis.indptr = std::move(csr.indptr);
    vis.indices = std::move(csr.indices);
  } else {  // a sample of positions: their rows in place, the others empty
    vis.indptr.assign(vps.positions.size() * O + 1, 0);
    for (size_t q = 0; q < work.size(); ++q)
      for (int o = 0; o < O; ++o)
        vis.indptr[work[q] * O + o + 1] = csr.indptr[q * O + o + 1] - csr.indptr[q * O + o];
    std::partial_sum(vis.indptr.begin(), vis.indptr.end(), vis.indptr.begin());
    vis.indices.resize(csr.indices.size());
    for (size_t q = 0; q < work.size(); ++q)
      for (int o = 0; o < O; ++o)
        std::copy(csr.indices.begin() + csr.indptr[q * O + o], csr.indices.begin() + csr.indptr[q * O + o + 1],
                  vis.indices.begin() + vis.indptr[work[q] * O + o]);
  }
  if (stats) {
    stats->rays = st.rays;
    stats->pairs_tested = st.pairs;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->seconds_setup = setup_s;
    stats->ray_seconds = st.kernel_seconds;
    stats->tiles = st.tiles;
    stats->device = st.device_name;
  }
  return vis;
}

}  // namespace

Visibility computeVisibility(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                             const BakeOptions& opt, VisibilityStats* stats,
                             const std::vector<int64_t>* only_positions, bool cast_rays,
                             const ProgressFn& progress) {
  std::string why;
  if (!opt.isValid(&why)) throw Error("invalid bake options: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  const auto& g = map.grid();
  const int O = vps.orientations();
  const kernels::PinholeCamera& cam = opt.camera;
  std::vector<kernels::CameraAxes> axes;
  for (int o = 0; o < O; ++o)
    axes.push_back(kernels::cameraAxes(vps.yaw_rad[o], opt.camera_pitch_down_deg * M_PI / 180.0 +
                                                           vps.tilt_rad[o]));
  const double reach = kernels::maxSeeingDistance(cam);
  const double sin_incidence = std::sin(opt.min_incidence_deg * M_PI / 180.0);
  const std::vector<ContainerBox> boxes = containerBoxes(targets);

  if (opt.backend == "cpu-dda" || opt.backend == "cuda") {
    std::vector<int64_t> work;
    if (only_positions) {
      work = *only_positions;
    } else {
      work.resize(vps.positions.size());
      std::iota(work.begin(), work.end(), int64_t{0});
    }
    return denseVisibility(map, targets, vps, opt, work, stats, progress);
  }
  std::unique_ptr<RayScene> scene;
  std::unique_ptr<octomap::OcTree> tree;
  const bool pixel = opt.backend == "embree-pixel";
  if (opt.backend == "reference") {
    tree = map.toOcTree();
  } else {
    QuadMesh faces = exposedFaces(map, opt.unknown_occludes);
    if (faces.quads.empty()) throw Error("the map has no surfaces to cast rays against");
    scene = std::make_unique<RayScene>(faces);
  }
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Pixel-centric lookups: target index by voxel index.
  std::vector<std::pair<int64_t, int32_t>> by_voxel;
  if (pixel) {
    for (size_t t = 0; t < targets.voxel.size(); ++t)
      by_voxel.emplace_back(targets.voxel[t], static_cast<int32_t>(t));
    std::sort(by_voxel.begin(), by_voxel.end());
  }

  std::vector<int64_t> work;
  if (only_positions) {
    work = *only_positions;
  } else {
    work.resize(vps.positions.size());
    for (size_t p = 0; p < work.size(); ++p) work[p] = static_cast<int64_t>(p);
  }
  // rows[p * O + o]: the sorted target indices seen from viewpoint (p, o).
  std::vector<std::vector<int32_t>> rows(vps.positions.size() * static_cast<size_t>(O));
  std::atomic<int64_t> rays{0}, pairs{0}, done{0}, ray_ns{0};
  auto timed = [&](auto&& cast) {
    const auto a = std::chrono::steady_clock::now();
    cast();
    ray_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - a).count();
  };
  std::mutex progress_mutex;
  struct Scratch {
    std::vector<float> org, dir, tfar, t_hit;
    std::vector<uint8_t> blocked;
    std::vector<int32_t> cand;
    std::vector<uint64_t> masks;
    std::vector<uint32_t> stamp;
    uint32_t epoch = 0;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  const size_t M = targets.points.size();

  tbb::parallel_for(tbb::blocked_range<size_t>(0, work.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
    Scratch& s = scratch.local();
    for (size_t w = range.begin(); w != range.end(); ++w) {
      const int64_t p = work[w];
      const double c[3] = {vps.positions[p][0], vps.positions[p][1], opt.floor() + opt.camera_height_m};
      if (pixel) {
        if (s.stamp.size() != M) s.stamp.assign(M, 0);
        const int step = opt.pixel_step;
        for (int o = 0; o < O; ++o) {
          ++s.epoch;
          s.org.clear();
          s.dir.clear();
          for (int v = step / 2; v < cam.height_px; v += step)
            for (int u = step / 2; u < cam.width_px; u += step) {
              double d[3];
              kernels::pixelRay(cam, axes[o], u, v, d);
              for (int a = 0; a < 3; ++a) {
                s.org.push_back(static_cast<float>(c[a]));
                s.dir.push_back(static_cast<float>(d[a]));
              }
            }
          const int n = static_cast<int>(s.dir.size() / 3);
          s.t_hit.resize(n);
          // Rays are cast to the far corner distance; depth is checked per hit below.
          timed([&] { scene->intersect(s.org.data(), s.dir.data(), n, static_cast<float>(reach), s.t_hit.data()); });
          rays += n;
          auto& row = rows[p * O + o];
          for (int q = 0; q < n; ++q) {
            const float t = s.t_hit[q];
            if (!std::isfinite(t)) continue;
            const double d[3] = {s.dir[3 * q], s.dir[3 * q + 1], s.dir[3 * q + 2]};
            const double depth = t * (d[0] * axes[o].forward[0] + d[1] * axes[o].forward[1] +
                                      d[2] * axes[o].forward[2]);
            if (depth < cam.min_range_m || depth > cam.max_range_m || -d[2] < sin_incidence) continue;
            const double hit[3] = {c[0] + t * d[0], c[1] + t * d[1], c[2] + t * d[2]};
            const int32_t i = g.cellOf(0, hit[0] + 1e-4 * d[0]), j = g.cellOf(1, hit[1] + 1e-4 * d[1]),
                          k = g.cellOf(2, hit[2] + 1e-4 * d[2]);
            if (!g.contains(i, j, k)) continue;
            const double top = g.origin_m[2] + (k + 1) * g.resolution_m;
            if (std::abs(hit[2] - top) > 1e-3) continue;  // a side face, not the top
            const int64_t idx = g.index(i, j, k);
            auto it = std::lower_bound(by_voxel.begin(), by_voxel.end(), std::make_pair(idx, int32_t{-1}));
            if (it == by_voxel.end() || it->first != idx) continue;
            if (s.stamp[it->second] == s.epoch) continue;
            s.stamp[it->second] = s.epoch;
            row.push_back(it->second);
          }
          std::sort(row.begin(), row.end());
        }
      } else {
        // Frustum tests first: the orientations that see each target in range.
        s.cand.clear();
        s.masks.clear();
        for (const auto& b : boxes) {
          const double dx = std::max({b.min_x - c[0], 0.0, c[0] - b.max_x});
          const double dy = std::max({b.min_y - c[1], 0.0, c[1] - b.max_y});
          if (dx * dx + dy * dy > reach * reach) continue;
          for (int64_t t = b.first; t < b.first + b.count; ++t) {
            const double v[3] = {targets.points[t][0] - c[0], targets.points[t][1] - c[1],
                                 targets.points[t][2] - c[2]};
            const double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if (d2 > reach * reach || d2 < cam.min_range_m * cam.min_range_m) continue;
            const uint64_t mask = kernels::frustumMask(cam, axes.data(), O, v, sin_incidence);
            if (!mask) continue;
            s.cand.push_back(static_cast<int32_t>(t));
            s.masks.push_back(mask);
          }
        }
        const int n = static_cast<int>(s.cand.size());
        pairs += n;
        s.blocked.assign(n, 0);
        if (cast_rays && n > 0) {
          if (scene) {
            s.org.resize(3 * n);
            s.dir.resize(3 * n);
            s.tfar.resize(n);
            for (int q = 0; q < n; ++q) {
              const auto& tp = targets.points[s.cand[q]];
              double v[3] = {tp[0] - c[0], tp[1] - c[1], tp[2] - c[2]};
              const double d = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
              for (int a = 0; a < 3; ++a) {
                s.org[3 * q + a] = static_cast<float>(c[a]);
                s.dir[3 * q + a] = static_cast<float>(v[a] / d);
              }
              s.tfar[q] = static_cast<float>(d - kTargetEpsilon_m);
            }
            timed([&] { scene->occluded(s.org.data(), s.dir.data(), s.tfar.data(), n, s.blocked.data()); });
          } else {
            const octomap::point3d origin(static_cast<float>(c[0]), static_cast<float>(c[1]),
                                          static_cast<float>(c[2]));
            timed([&] {
            for (int q = 0; q < n; ++q) {
              const auto& tp = targets.points[s.cand[q]];
              const octomap::point3d v(tp[0] - origin.x(), tp[1] - origin.y(), tp[2] - origin.z());
              const double range = v.norm() - kTargetEpsilon_m;
              octomap::point3d end;
              const bool hit = tree->castRay(origin, v, end, !opt.unknown_occludes, range);
              // castRay's false means "max range reached" or "unknown reached": tell them apart.
              s.blocked[q] = hit || (end - origin).norm() <= range;
            }
            });
          }
          rays += n;
        }
        for (int q = 0; q < n; ++q) {
          if (s.blocked[q]) continue;
          for (uint64_t mask = s.masks[q]; mask; mask &= mask - 1)
            rows[p * O + __builtin_ctzll(mask)].push_back(s.cand[q]);
        }
        // Targets were visited in index order: every row is already sorted.
      }
      const int64_t d = ++done;
      if (progress && (d % std::max<int64_t>(1, static_cast<int64_t>(work.size()) / 50) == 0)) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress("visibility", static_cast<double>(d) / work.size());
      }
    }
  });
  Visibility vis;
  vis.indptr.assign(rows.size() + 1, 0);
  for (size_t r = 0; r < rows.size(); ++r) vis.indptr[r + 1] = vis.indptr[r] + static_cast<int64_t>(rows[r].size());
  vis.indices.reserve(static_cast<size_t>(vis.indptr.back()));
  for (auto& row : rows) {
    vis.indices.insert(vis.indices.end(), row.begin(), row.end());
    std::vector<int32_t>().swap(row);
  }
  if (stats) {
    stats->device = "cpu";
    stats->rays = rays;
    stats->pairs_tested = pairs;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->seconds_setup = setup_s;
    stats->ray_seconds = static_cast<double>(ray_ns) * 1e-9;
  }
  return vis;
}

}  // namespace vantage
