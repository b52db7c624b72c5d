// Benchmark of the bake: per-phase time and memory, rays/s of each visibility backend, and the
// baselines measured in the same run on the same rays:
//   - reference (OctoMap castRay, target-centric) on a subsample of positions;
//   - the target-centric stage with ray casting switched off (the bookkeeping floor);
//   - a per-pixel OctoMap castRay bake (640×480 rays per view), timed on a few views and
//     extrapolated to all viewpoints.
// Usage: bench_bake [--runs N] [--semantics maps/semantics.yaml] [--keep DIR] WORLD_OR_MAP...
// --keep DIR leaves each input's map (DIR/NAME.bt) and bundle (DIR/NAME_bundle) behind.
#include <octomap/OcTree.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "vantage/config/semantics.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"
#include "vantage/core/sparse.h"
#include "vantage/densebake/lockstep_walk.h"
#include "vantage/densebake/pair_frusta.h"
#include "vantage/kernels/visibility.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/ray_scene.h"

using namespace vantage;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// CPU seconds of this process (every thread), or of the calling thread: on a shared virtual
/// machine these do not count the time another guest held the core, which wall time does.
double cpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
double peakMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}
double rssMiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The dense problem's pair test (what its passes run).
kernels::PairTest pairTestOf(const densebake::Problem& dp) {
  kernels::PairTest test;
  test.camera = dp.camera;
  test.axes = dp.axes.data();
  test.orientations = dp.orientations();
  test.sin_incidence = dp.sin_incidence;
  test.target_epsilon_m = dp.target_epsilon_m;
  test.reach_m = dp.reach();
  return test;
}

/// The occlusion segments of every 7th work item of the dense problem: the pairs the pair test
/// (kernels::pairFrustum, as every backend runs it) sends to the walk, ending as pairVisibility's.
std::vector<densebake::WalkSegment> walkSegments(const densebake::Problem& dp) {
  const densebake::WorkList wl = densebake::makeWorkList(dp);
  const kernels::PairTest test = pairTestOf(dp);
  std::vector<densebake::WalkSegment> segs;
  for (int64_t it = 0; it < wl.items(); it += 7) {
    const auto& cf = dp.cameras[wl.position[it]];
    densebake::WalkSegment s{{cf[0], cf[1], cf[2]}, {}};
    const int64_t count = wl.offset[it + 1] - wl.offset[it];
    for (int64_t t = wl.first_target[it]; t < wl.first_target[it] + count; ++t) {
      const double x[3] = {dp.targets[t][0], dp.targets[t][1], dp.targets[t][2]};
      kernels::PairRay ray;
      if (!kernels::pairFrustum(test, s.a, x, &ray)) continue;
      kernels::occlusionSegmentEnd(test, s.a, ray, s.b);
      segs.push_back(s);
    }
  }
  return segs;
}

/// OctoMap castRay on the full-resolution pixel rays of two views (every other row): the
/// per-pixel baseline's rays/s, on one core. @param[out] rays how many were cast.
double perPixelCastRayRate(const octomap::OcTree& tree, const Viewpoints& vps,
                           const std::vector<int64_t>& few, const BakeOptions& opt, int64_t* rays) {
  const kernels::PinholeCamera& cam = opt.camera;
  const auto t_px = Clock::now();
  int64_t castrays = 0;
  for (int view = 0; view < 2; ++view) {
    const auto& pos = vps.positions[few[view % few.size()]];
    const kernels::CameraAxes ax =
        kernels::cameraAxes(vps.yaw_rad[view], opt.camera_pitch_down_deg * M_PI / 180);
    const octomap::point3d o(pos[0], pos[1], static_cast<float>(opt.camera_height_m));
    for (int v = 0; v < cam.height_px; v += 2)  // every other row: half the rays, scaled below
      for (int u = 0; u < cam.width_px; ++u) {
        double d[3];
        kernels::pixelRay(cam, ax, u, v, d);
        octomap::point3d end;
        tree.castRay(o, octomap::point3d(d[0], d[1], d[2]), end, false, cam.max_range_m * 1.3);
        ++castrays;
      }
  }
  *rays = castrays;
  return castrays / since(t_px);
}

/// The occlusion walk alone (densebake::segmentsClear in `lanes` lanes, 0: kernels::segmentClear
/// one at a time), one thread, `runs` times over `segs`. @return the median rays per CPU second;
/// @param[out] clear each segment's answer.
double walkRate(const densebake::Problem& dp, const std::vector<densebake::WalkSegment>& segs,
                int runs, int lanes, std::vector<uint8_t>* clear) {
  const kernels::OccupancyGridView view = dp.view();
  const densebake::BlockingBits bits = densebake::BlockingBits::of(view);
  clear->assign(segs.size(), 0);
  std::vector<double> walk_s;
  for (int k = 0; k < runs; ++k) {
    const double c0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    densebake::segmentsClear(view, bits, segs.data(), static_cast<int64_t>(segs.size()),
                             clear->data(), lanes);
    walk_s.push_back(cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - c0);
  }
  return segs.size() / median(walk_s);
}

/// The frustum test alone (densebake::pairFrusta in `lanes` lanes, 0: kernels::pairFrustum pair
/// by pair) on every work item's pairs, all orientations candidates, one thread, `runs` times.
/// @return the median pairs per CPU second; @param[out] digest a hash of every pair's mask, in
/// order (what the two variants must agree on), pairs how many were tested.
double frustumRate(const densebake::Problem& dp, int runs, int lanes, uint64_t* digest,
                   int64_t* pairs) {
  const densebake::WorkList wl = densebake::makeWorkList(dp);
  const kernels::PairTest test = pairTestOf(dp);
  int64_t longest = 0;
  for (int64_t it = 0; it < wl.items(); ++it)
    longest = std::max(longest, wl.offset[it + 1] - wl.offset[it]);
  std::vector<uint64_t> masks(static_cast<size_t>(longest));
  std::vector<kernels::PairRay> rays(masks.size());
  std::vector<double> s;
  for (int k = 0; k < runs; ++k) {
    uint64_t h = 0;
    const double c0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    for (int64_t it = 0; it < wl.items(); ++it) {
      const auto& cf = dp.cameras[wl.position[it]];
      const double c[3] = {cf[0], cf[1], cf[2]};
      const int64_t n = wl.offset[it + 1] - wl.offset[it];
      densebake::pairFrusta(test, c, dp.targets[wl.first_target[it]].data(), n, ~uint64_t{0},
                            masks.data(), rays.data(), lanes);
      for (int64_t i = 0; i < n; ++i) h = (h ^ masks[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
    s.push_back(cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - c0);
    *digest = h;
  }
  *pairs = wl.threads();
  return static_cast<double>(wl.threads()) / median(s);
}

/// The dense pipeline (tile set-up, count, fill, sort) on every core with the given count pass:
/// rays per CPU second (per core), median of `runs`. A ray is a segment answered: walked, or
/// skipped as clear by the free-space table (RunOptions::skip_free_space).
double passRate(const densebake::Problem& dp, int runs, densebake::CpuPass pass, int lanes = -1,
                bool skip_free_space = true) {
  densebake::RunOptions run;
  run.cpu_pass = pass;
  run.walk_lanes = lanes;
  run.skip_free_space = skip_free_space;
  std::vector<double> s;
  int64_t rays = 0;
  for (int k = 0; k < runs; ++k) {
    densebake::RunStats st;
    const double c0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    densebake::computeVisibility(dp, run, &st);
    s.push_back(cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
    rays = st.rays + st.skipped;
  }
  return static_cast<double>(rays) / median(s);
}

/// A benchmark input: the map (read, or built from a world and written where --keep says).
struct Input {
  std::unique_ptr<octomap::OcTree> tree;
  fs::path map_file;
};
Input loadInput(const std::string& in, const fs::path& keep) {
  Input input;
  input.map_file = in;
  const std::string ext = fs::path(in).extension().string();
  if (ext == ".bt" || ext == ".ot") {
    input.tree = readOctoMap(in);
    return input;
  }
  input.tree = buildMap(loadWorld(in), MapOptions{}).tree;
  input.map_file = keep.empty() ? fs::temp_directory_path() /
                                      ("bench_bake_map_" + std::to_string(getpid()) + ".bt")
                                : keep / (fs::path(in).stem().string() + ".bt");
  writeOctoMap(*input.tree, input.map_file, true);
  return input;
}

/// The whole bake as vantage bake runs it (map already in memory as an OcTree), `runs` times,
/// bundle written; @return the wall times. The last run's map, result and options (with the
/// detected floor, so later stages measure from it) are left in *map, *r, *opt.
/// Whole bakes: the OctoMap tree to the voxel grid, bake(), the bundle written.
struct WholeBakes {
  std::vector<double> whole, grid, bake, write;  ///< seconds per run
};
WholeBakes wholeBakes(const octomap::OcTree& tree, const Semantics& sem,
                      const bundle::Provenance& provenance, const std::string& in,
                      const fs::path& keep, int runs, VoxelMap* map, BakeResult* r,
                      BakeOptions* opt) {
  const fs::path out =
      keep.empty() ? fs::temp_directory_path() / ("bench_bake_bundle_" + std::to_string(getpid()))
                   : keep / (fs::path(in).stem().string() + "_bundle");
  WholeBakes w;
  for (int k = 0; k < runs; ++k) {
    const auto t0 = Clock::now();
    *map = VoxelMap::fromOcTree(tree);
    const auto t1 = Clock::now();
    *r = bake(*map, sem, *opt);
    opt->floor_height_m = r->floor_height_m;
    const auto t2 = Clock::now();
    writeBundle(out, *r, *opt, provenance, true);
    w.whole.push_back(since(t0));
    w.grid.push_back(std::chrono::duration<double>(t1 - t0).count());
    w.bake.push_back(std::chrono::duration<double>(t2 - t1).count());
    w.write.push_back(since(t2));
  }
  if (keep.empty()) fs::remove_all(out);
  return w;
}

/// V and Vᵀ's files as the bundle writer makes them (format 2: V packed, Vᵀ as the bake packed it)
/// and as format 1 did (plain int32 CSR, the baseline), each written and then hashed as the
/// manifest takes it, V and Vᵀ on two threads; seconds per run and bytes.
struct VisibilityFiles {
  std::vector<double> packed_s, plain_s;
  uintmax_t packed_bytes = 0, plain_bytes = 0;
};
VisibilityFiles visibilityFiles(const BakeResult& r, int runs) {
  const fs::path dir = fs::temp_directory_path() / ("bench_bake_v_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const CsrPattern vt = unpackPattern(PackedRows(r.visibility_t));  // format 1's Vᵀ
  const auto both = [](const std::function<void()>& vt_files,
                       const std::function<void()>& v_files) {
    std::thread t(vt_files);
    v_files();
    t.join();
  };
  const auto write = [&](const fs::path& file, const auto& values) {
    writeNpy(file, {static_cast<int64_t>(values.size())}, values);
    sha256File(file);
  };
  const auto packed = [&](const PackedPattern& p, const std::string& name) {
    write(dir / (name + "_offsets.npy"), p.offsets);
    write(dir / (name + "_rows.npy"), p.bytes);
  };
  const auto plain = [&](const CsrPattern& a, const std::string& name) {
    write(dir / (name + "_indptr.npy"), a.indptr);
    write(dir / (name + "_indices.npy"), a.indices);
  };
  VisibilityFiles out;
  for (int k = 0; k < runs; ++k) {
    auto t0 = Clock::now();
    both([&] { packed(r.visibility_t, "visibility_t"); },
         [&] { packed(packPattern(r.visibility), "visibility"); });
    out.packed_s.push_back(since(t0));
    t0 = Clock::now();
    both([&] { plain(vt, "visibility_t"); }, [&] { plain(r.visibility, "visibility"); });
    out.plain_s.push_back(since(t0));
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    (n.find("_indptr") != std::string::npos || n.find("_indices") != std::string::npos
         ? out.plain_bytes
         : out.packed_bytes) += e.file_size();
  }
  fs::remove_all(dir);
  return out;
}

/// The visibility stage's rates on one map: embree with rays and with ray casting off, the
/// reference against embree on the same sample of positions, cpu-dda per core.
struct StageRates {
  VisibilityStats embree, reference;
  std::vector<int64_t> sample;            ///< the positions the reference was timed on
  double with_rays_s = 0, no_rays_s = 0;  ///< medians, without the scene build
  double embree_rate = 0, ref_rate = 0, emb_rate_sample = 0, dda_rate = 0;  ///< rays/s
  double embree16_rate = 0;  ///< embree in packets of 16 rays (before packets of native width)
};
StageRates stageRates(const VoxelMap& map, const BakeResult& r, const BakeOptions& opt, int runs,
                      unsigned cores) {
  StageRates out;
  const auto& vps = r.viewpoints;
  const auto& targets = r.containers.targets;
  // Visibility stage: with rays, and the same stage with ray casting off.
  // Stage times without the scene build (which both variants share).
  std::vector<double> with_rays, no_rays, ray_s;
  VisibilityStats& st = out.embree;
  for (int k = 0; k < runs; ++k) {
    computeVisibility(map, targets, vps, opt, &st);
    with_rays.push_back(st.seconds - st.seconds_setup);
    ray_s.push_back(st.ray_seconds);
    VisibilityStats s0;
    VisibilityRequest frustum_only;
    frustum_only.cast_rays = false;
    computeVisibility(map, targets, vps, opt, &s0, frustum_only);
    no_rays.push_back(s0.seconds - s0.seconds_setup);
  }
  out.with_rays_s = median(with_rays);
  out.no_rays_s = median(no_rays);
  out.embree_rate = st.rays / median(ray_s);  // per core: ray time summed over threads
  {
    // The same rays in packets of 16, what every CPU cast before the native width.
    const char* old = std::getenv("VANTAGE_EMBREE_PACKET");
    const std::string kept = old ? old : "";
    setenv("VANTAGE_EMBREE_PACKET", "16", 1);
    std::vector<double> ray16_s;
    VisibilityStats s16;
    for (int k = 0; k < runs; ++k) {
      computeVisibility(map, targets, vps, opt, &s16);
      ray16_s.push_back(s16.ray_seconds);
    }
    if (old)
      setenv("VANTAGE_EMBREE_PACKET", kept.c_str(), 1);
    else
      unsetenv("VANTAGE_EMBREE_PACKET");
    out.embree16_rate = s16.rays / median(ray16_s);
  }
  // Reference vs Embree on the same subsample of positions.
  std::vector<int64_t>& sample = out.sample;
  const int64_t step = std::max<int64_t>(1, static_cast<int64_t>(vps.positions.size()) / 150);
  for (int64_t p = 0; p < static_cast<int64_t>(vps.positions.size()); p += step)
    sample.push_back(p);
  BakeOptions ref = opt;
  ref.backend = Backend::kReference;
  VisibilityStats& sr = out.reference;
  VisibilityStats se;
  computeVisibility(map, targets, vps, ref, &sr, {&sample});
  std::vector<double> emb_sample;
  for (int k = 0; k < runs; ++k) {
    computeVisibility(map, targets, vps, opt, &se, {&sample});
    emb_sample.push_back(se.ray_seconds);
  }
  if (se.rays != sr.rays) throw Error("internal: reference and embree cast different rays");
  out.ref_rate = sr.rays / sr.ray_seconds;
  out.emb_rate_sample = se.rays / median(emb_sample);
  // The kernels' DDA (cpu-dda) on every pair, like Embree above.
  BakeOptions dda = opt;
  dda.backend = Backend::kCpuDda;
  std::vector<double> dda_s;
  VisibilityStats sd;
  for (int k = 0; k < runs; ++k) {
    computeVisibility(map, targets, vps, dda, &sd);
    dda_s.push_back(sd.ray_seconds);
  }
  // Per core: the passes ran on every core (wall time), frustum tests included.
  out.dda_rate = static_cast<double>(sd.rays + sd.rays_skipped) / (median(dda_s) * cores);
  return out;
}

/// The results table's header row.
std::string tableHeader(unsigned cores) {
  std::ostringstream t;
  t << "| input | containers / cells | viewpoints | V nnz | phase times (s) | whole bake s | "
       "RSS after MiB | embree scene: merged faces / build s | occlusion rays | embree M rays/s (1 "
       "core / "
    << cores
    << " cores) | cpu-dda M rays/s per core: in the bake (wall) / dense pipeline per CPU "
       "second, batched with the lock-step walk ("
    << densebake::lockstepLanes()
    << " lanes) and free-space skipping / the same without skipping (before) / batched with the "
       "scalar walk, skipping / one pair at a time / DDA walk alone "
       "per CPU second, 1 thread, lock-step / scalar | visibility "
       "s: rays / no rays | reference M rays/s (1 core) | embree / reference, same rays | "
       "pixel 80x60 M rays/s (1 core) | per-pixel castRay bake (extrapolated) | "
       "target-centric speed-up |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  return t.str();
}

/// The second table's header row.
std::string secondHeader() {
  std::ostringstream t;
  t << "| input | embree occlusion M rays/s per core: packets of " << RayScene::defaultPacketWidth()
    << " (native) / packets of 16 (before) | frustum test alone, M pairs per CPU second, "
       "1 thread: "
    << densebake::frustumLanes() << " lanes / pairFrustum pair by pair (before) |\n"
    << "|---|---|---|\n";
  return t.str();
}

/// Command-line options.
struct Options {
  int runs = 3;
  std::string semantics_path = std::string(VANTAGE_SOURCE_DIR) + "/maps/semantics.yaml";
  fs::path keep;  ///< --keep DIR: leave each input's map and bundle there (a bundle vantage reads)
  std::vector<std::string> inputs;
  std::vector<std::string> args;  ///< the whole command line, for the bundles' provenance
};

/// Reads the command line into *opt; returns false (after printing usage) when no input is given.
bool parseOptions(int argc, char** argv, Options* opt) {
  opt->args.assign(argv, argv + argc);
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      opt->runs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--semantics") && i + 1 < argc)
      opt->semantics_path = argv[++i];
    else if (!std::strcmp(argv[i], "--keep") && i + 1 < argc)
      opt->keep = argv[++i];
    else
      opt->inputs.push_back(argv[i]);
  }
  if (opt->inputs.empty()) {
    std::cerr << "usage: bench_bake [--runs N] [--semantics S.yaml] [--keep DIR] WORLD_OR_MAP...\n";
    return false;
  }
  return true;
}

/// The dense pipeline's pieces timed alone on one map: the occlusion walk and the frustum test
/// (one thread, in lanes and one at a time), and the dense passes on every core.
struct DenseRates {
  double walk_rate = 0, walk_scalar = 0;        ///< rays per CPU second: lock-step / scalar
  int64_t blocked = 0;                          ///< walked segments found blocked
  size_t segments = 0;                          ///< segments the walk was timed on
  double frustum_rate = 0, frustum_scalar = 0;  ///< pairs per CPU second: lanes / pair by pair
  int64_t pairs = 0;                            ///< pairs the frustum test was timed on
  double passes_batched = 0, passes_no_skip = 0, passes_scalar = 0, passes_per_pair = 0;
};
/// @param[in] segs the walk's segments (walkSegments(dp)).
DenseRates denseRates(const densebake::Problem& dp, const std::vector<densebake::WalkSegment>& segs,
                      int runs) {
  DenseRates d;
  std::vector<uint8_t> clear, clear_scalar;
  const int lanes = densebake::lockstepLanes();
  d.walk_rate = walkRate(dp, segs, runs, lanes, &clear);
  d.walk_scalar = walkRate(dp, segs, runs, 0, &clear_scalar);
  if (clear != clear_scalar) throw Error("the lock-step and scalar walks disagree");
  d.blocked = std::count(clear.begin(), clear.end(), uint8_t{0});
  d.segments = segs.size();
  // The frustum test alone, one thread: in lanes, and pair by pair.
  uint64_t digest = 0, digest_scalar = 0;
  const int frustum_lanes = densebake::frustumLanes();
  d.frustum_rate = frustumRate(dp, runs, frustum_lanes, &digest, &d.pairs);
  d.frustum_scalar = frustumRate(dp, runs, 0, &digest_scalar, &d.pairs);
  if (digest != digest_scalar) throw Error("the frustum test in lanes and pair by pair disagree");
  // The dense passes alone on every core: batched with the lock-step walk and with the
  // scalar one, and the CPU pass before the batched one.
  d.passes_batched = passRate(dp, runs, densebake::CpuPass::kBatched);
  d.passes_no_skip = passRate(dp, runs, densebake::CpuPass::kBatched, -1, false);
  d.passes_scalar = passRate(dp, runs, densebake::CpuPass::kBatched, 0);
  d.passes_per_pair = passRate(dp, runs, densebake::CpuPass::kPerPair);
  return d;
}

/// The pixel-centric baselines on a few of the reference's positions: Embree at 80×60, and
/// per-pixel OctoMap castRay at full resolution, extrapolated to every view.
struct PixelRates {
  VisibilityStats embree;   ///< pixel-centric Embree at 80×60
  double castray_rate = 0;  ///< castRay rays/s, one core
  int64_t castrays = 0;     ///< rays castRay was timed on
  double pixel_bake_s = 0;  ///< the per-pixel castRay bake, extrapolated
};
PixelRates pixelRates(const octomap::OcTree& tree, const VoxelMap& map, const BakeResult& r,
                      const BakeOptions& opt, const std::vector<int64_t>& sample) {
  PixelRates out;
  const auto& vps = r.viewpoints;
  // Pixel-centric at 80×60 on a few positions.
  std::vector<int64_t> few(sample.begin(), sample.begin() + std::min<size_t>(sample.size(), 20));
  BakeOptions px = opt;
  px.backend = Backend::kEmbreePixel;
  px.pixel_step = 8;
  computeVisibility(map, r.containers.targets, vps, px, &out.embree, {&few});
  // Per-pixel OctoMap castRay: full-resolution pixel rays of two views, extrapolated.
  const kernels::PinholeCamera& cam = opt.camera;
  out.castray_rate = perPixelCastRayRate(tree, vps, few, opt, &out.castrays);
  out.pixel_bake_s =
      static_cast<double>(vps.count()) * cam.width_px * cam.height_px / out.castray_rate;
  return out;
}

/// Everything measured on one input.
struct InputResult {
  BakeResult r;
  WholeBakes wb;
  VisibilityFiles vf;
  double rss = 0;  ///< MiB after the whole bakes
  StageRates rates;
  DenseRates dense;
  PixelRates px;
  int width_px = 0, height_px = 0;  ///< the camera's
};

/// Runs every measurement on input `in` (a world or a map), in the order they always ran.
InputResult measureInput(const std::string& in, const Options& o, const Semantics& sem,
                         unsigned cores) {
  InputResult m;
  const Input input = loadInput(in, o.keep);
  const octomap::OcTree* tree = input.tree.get();
  // A bundle that vantage info and vantage plan accept: its provenance names the map baked.
  const bundle::Provenance provenance =
      bundle::provenanceFor(input.map_file, o.semantics_path, o.args, "bench_bake");
  VoxelMap map;
  BakeOptions opt;
  m.wb = wholeBakes(*tree, sem, provenance, in, o.keep, o.runs, &map, &m.r, &opt);
  m.vf = visibilityFiles(m.r, o.runs);
  if (o.keep.empty() && input.map_file != in) fs::remove(input.map_file);
  m.rss = rssMiB();
  m.rates = stageRates(map, m.r, opt, o.runs, cores);
  BakeOptions dda = opt;
  dda.backend = Backend::kCpuDda;
  // The occlusion walk alone, one thread, on the segments of every 7th work item.
  const densebake::Problem dp = denseProblem(map, m.r.containers.targets, m.r.viewpoints, dda);
  const std::vector<densebake::WalkSegment> segs = walkSegments(dp);
  m.dense = denseRates(dp, segs, o.runs);
  m.px = pixelRates(*tree, map, m.r, opt, m.rates.sample);
  m.width_px = opt.camera.width_px;
  m.height_px = opt.camera.height_px;
  return m;
}

/// Appends input `in`'s row of the second table (embree packets, frustum test) to *second.
void writeSecondRow(const std::string& in, const InputResult& m, std::ostringstream* second) {
  const StageRates& rates = m.rates;
  const DenseRates& d = m.dense;
  *second << std::fixed << std::setprecision(2) << "| " << fs::path(in).filename().string() << " | "
          << rates.embree_rate / 1e6 << " / " << rates.embree16_rate / 1e6 << " ("
          << rates.embree_rate / rates.embree16_rate << "x) | " << d.frustum_rate / 1e6 << " / "
          << d.frustum_scalar / 1e6 << " (" << d.frustum_rate / d.frustum_scalar << "x) on "
          << d.pairs << " pairs |\n";
}

/// Appends input `in`'s row of the results table to *table.
void writeTableRow(const std::string& in, const InputResult& m, unsigned cores,
                   std::ostringstream* table) {
  const BakeResult& r = m.r;
  const StageRates& rates = m.rates;
  const VisibilityStats& st = rates.embree;
  const DenseRates& d = m.dense;
  const VisibilityStats& sp = m.px.embree;
  std::ostringstream phases;
  phases << std::fixed << std::setprecision(3);
  for (const auto& [name, s] : r.seconds) phases << name << " " << s << "; ";
  *table << std::fixed << std::setprecision(2) << "| " << fs::path(in).filename().string() << " | "
         << r.containers.containers.size() << " / " << r.containers.targets.points.size() << " | "
         << r.viewpoints.count() << " | " << r.visibility.nnz() << " | " << phases.str() << " | "
         << median(m.wb.whole) << " | " << m.rss << " | " << st.occluder_faces << " / "
         << std::setprecision(3) << st.seconds_setup << std::setprecision(2) << " | " << st.rays
         << " | " << rates.embree_rate / 1e6 << " / " << rates.embree_rate * cores / 1e6 << " | "
         << rates.dda_rate / 1e6 << " / " << d.passes_batched / 1e6 << " / "
         << d.passes_no_skip / 1e6 << " (" << d.passes_batched / d.passes_no_skip << "x) / "
         << d.passes_scalar / 1e6 << " / " << d.passes_per_pair / 1e6 << " / " << d.walk_rate / 1e6
         << " / " << d.walk_scalar / 1e6 << " | " << rates.with_rays_s << " / " << rates.no_rays_s
         << " (" << rates.with_rays_s / rates.no_rays_s << "x) | " << rates.ref_rate / 1e6 << " | "
         << rates.emb_rate_sample / rates.ref_rate << "x | " << sp.rays / sp.ray_seconds / 1e6
         << " | " << std::setprecision(0) << m.px.pixel_bake_s << " s at " << std::setprecision(2)
         << m.px.castray_rate / 1e6 << " M rays/s | " << std::setprecision(0)
         << m.px.pixel_bake_s / (rates.with_rays_s + st.seconds_setup) << "x |\n";
}

/// Appends input `in`'s note (the whole bake's parts, the bundle's files, sample sizes) to *notes.
void writeNotes(const std::string& in, const InputResult& m, std::ostringstream* notes) {
  const WholeBakes& wb = m.wb;
  const VisibilityFiles& vf = m.vf;
  const VisibilityStats& sr = m.rates.reference;
  const auto& vps = m.r.viewpoints;
  *notes << "- " << in << ": whole bake " << std::setprecision(3) << median(wb.whole)
         << " s = tree to voxel grid " << median(wb.grid) << " s + bake() " << median(wb.bake)
         << " s + bundle written " << median(wb.write)
         << " s (medians); V and Vᵀ packed, written and hashed in " << median(vf.packed_s) << " s, "
         << vf.packed_bytes / 1048576.0 << " MiB, against plain CSR (bundle format 1) "
         << median(vf.plain_s) << " s, " << vf.plain_bytes / 1048576.0 << " MiB ("
         << 100.0 * vf.packed_bytes / std::max<uintmax_t>(1, vf.plain_bytes)
         << "% of the bytes); DDA walk alone timed on " << m.dense.segments << " segments ("
         << 100.0 * m.dense.blocked / std::max<size_t>(1, m.dense.segments)
         << "% blocked); reference timed on " << m.rates.sample.size() << " of "
         << vps.positions.size() << " positions (" << sr.rays << " rays, " << std::setprecision(2)
         << sr.seconds << " s); per-pixel castRay timed on " << m.px.castrays
         << " rays of 2 views and extrapolated to " << vps.count() << " views x "
         << m.width_px * m.height_px << " rays.\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseOptions(argc, argv, &o)) return 2;
  try {
    const Semantics sem =
        config::readSemantics(o.semantics_path);  // exactly what vantage bake reads
    std::ostringstream table, notes, second;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    table << tableHeader(cores);
    second << secondHeader();
    for (const std::string& in : o.inputs) {
      std::cerr << "bench_bake: " << in << "\n";
      const InputResult m = measureInput(in, o, sem, cores);
      writeSecondRow(in, m, &second);
      writeTableRow(in, m, cores, &table);
      writeNotes(in, m, &notes);
    }
    std::cout << "# vantage bake benchmark (" << o.runs << " runs, medians; "
              << sysconf(_SC_NPROCESSORS_ONLN) << " cores; peak RSS " << std::fixed
              << std::setprecision(0) << peakMiB() << " MiB)\n\n"
              << table.str() << "\n"
              << notes.str() << "\n"
              << second.str();
  } catch (const Error& e) {
    std::cerr << "bench_bake: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
