// Latency of the runtime on real bundles: one next-best-view decision (travel times + scoring)
// and one observation update, p50/p99 over a simulated search, and the runtime's memory against
// the bundle's size. Usage: bench_runtime BUNDLE... (bundles made by vantage bake).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numeric>
#include <queue>
#include <random>

#include "vantage/core/error.h"
#include "vantage/core/sparse.h"
#include "vantage/runtime/search.h"
#include "vantage/runtime/session.h"

using namespace vantage;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}
double peakMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}
uintmax_t folderBytes(const std::filesystem::path& d) {
  uintmax_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(d))
    if (e.path().extension() == ".npy" || e.path().filename() == "manifest.json")
      n += e.file_size();
  return n;
}
/// The previous layout, kept as the baseline: V and Vᵀ as plain int32 CSR arrays (bundle format
/// 1), and the observation update (SearchState::observe) over them.
struct PlainState {
  CsrPattern v, vt;
  std::vector<uint8_t> explored;
  std::vector<int32_t> new_area;
  explicit PlainState(const Bundle& b)
      : v(unpackPattern(b.visibility())), vt(unpackPattern(b.visibilityT())) {
    explored.assign(static_cast<size_t>(b.cells()), 0);
    for (int64_t r = 0; r < v.rows; ++r)
      new_area.push_back(static_cast<int32_t>(v.indptr[r + 1] - v.indptr[r]));
  }
  int64_t observe(int64_t viewpoint) {
    int64_t added = 0;
    for (int64_t k = v.indptr[viewpoint]; k < v.indptr[viewpoint + 1]; ++k) {
      const int32_t c = v.indices[k];
      if (explored[c]) continue;
      explored[c] = 1;
      ++added;
      for (int64_t n = vt.indptr[c]; n < vt.indptr[c + 1]; ++n) --new_area[vt.indices[n]];
    }
    return added;
  }
  static int64_t bytes(const CsrPattern& a) { return 8 * (a.rows + 1) + 4 * a.nnz(); }
};

/// The previous method, kept as the baseline: Dijkstra on a binary heap with bounds tests per
/// neighbour (the runtime's travelTimes before the two-queue version), distances only.
std::vector<double> heapDistances(const Bundle& b, int32_t start) {
  const int W = b.grid_width, H = b.grid_height;
  std::vector<double> dist(static_cast<size_t>(W) * H, std::numeric_limits<double>::infinity());
  std::vector<int32_t> previous(dist.size(), -1);
  using Item = std::pair<double, int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[start] = 0;
  q.push({0, start});
  const double diag = b.stride_m * std::sqrt(2.0);
  auto free = [&](int u, int w) {
    return u >= 0 && w >= 0 && u < W && w < H && b.position_of_cell[w * W + u] >= 0;
  };
  while (!q.empty()) {
    const auto [d, c] = q.top();
    q.pop();
    if (d > dist[c]) continue;
    const int u = c % W, w = c / W;
    for (int dw = -1; dw <= 1; ++dw)
      for (int du = -1; du <= 1; ++du) {
        if ((!du && !dw) || !free(u + du, w + dw)) continue;
        if (du && dw && (!free(u + du, w) || !free(u, w + dw))) continue;
        const int32_t n = (w + dw) * W + (u + du);
        const double nd = d + (du && dw ? diag : b.stride_m);
        if (nd < dist[n]) {
          dist[n] = nd;
          previous[n] = c;
          q.push({nd, n});
        }
      }
  }
  return dist;
}

/// The previous scoring: viewpointTime for every viewpoint (viewpoint_time policy, no region).
int64_t previousBest(const Bundle& b, const SearchState& s, const TravelTimes& tt,
                     const Pose2& robot, const RobotOptions& r) {
  const double remaining = static_cast<double>(b.cells() - s.exploredCount());
  double best_score = -1, best_time = 1e300;
  int64_t best = -1;
  for (int64_t v = 0; v < b.viewpoints(); ++v) {
    if (!std::isfinite(tt.distance_m[b.cell_of_position[v / b.orientations]])) continue;
    const int32_t newa = s.newArea(v);
    if (newa <= 0) continue;
    const double t = viewpointTime(b, tt, robot, v, r);
    const double score = newa / remaining / t;
    if (score > best_score || (score == best_score && t < best_time)) {
      best_score = score;
      best_time = t;
      best = v;
    }
  }
  return best;
}

/// Where the simulated search starts: in the largest free region (real maps have small
/// disconnected free islands): of 20 random positions (mt19937 seeded 1), the one from which the
/// most cells are reachable.
Pose2 startPose(const Bundle& b) {
  std::mt19937 rng(1);
  Pose2 pose;
  size_t best_reach = 0;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const auto& p0 =
        b.positions[std::uniform_int_distribution<size_t>(0, b.positions.size() - 1)(rng)];
    const Pose2 cand{p0[0], p0[1], 0};
    const TravelTimes tt = travelTimes(b, cand);
    const size_t reach = static_cast<size_t>(std::count_if(
        tt.distance_m.begin(), tt.distance_m.end(), [](double d) { return std::isfinite(d); }));
    if (reach > best_reach) {
      best_reach = reach;
      pose = cand;
    }
  }
  return pose;
}

/// Milliseconds of each step of the simulated search, one entry per decision.
struct SearchTimes {
  std::vector<double> decide_ms, travel_ms, observe_ms, previous_ms, full_ms, plain_ms;
};

/// Times the previous method (heap Dijkstra + per-viewpoint scoring) on the same state as
/// decision `d`, into *previous_ms; returns false (after saying why) if it decides otherwise.
bool timePreviousMethod(const Bundle& b, const SearchState& s, const TravelTimes& tt,
                        const Pose2& pose, const RobotOptions& r, const Decision& d,
                        std::vector<double>* previous_ms) {
  const auto p0 = Clock::now();
  TravelTimes heap;
  heap.distance_m = heapDistances(b, tt.start_cell);
  const int64_t before = previousBest(b, s, heap, pose, r);
  previous_ms->push_back(ms(p0, Clock::now()));
  if (before != d.viewpoint || heap.distance_m != tt.distance_m) {
    std::cerr << "bench_runtime: the previous method decides " << before << ", this one "
              << d.viewpoint << "\n";
    return false;
  }
  return true;
}

/// Times the packed and the plain update of `viewpoint`, in turn first (the first one meets
/// colder caches); returns false (after saying why) if they add different cells.
bool timeUpdates(int step, int64_t viewpoint, SearchState* s, PlainState* plain,
                 SearchTimes* times) {
  int64_t added = 0, plain_added = 0;
  const auto packed = [&] {
    const auto t = Clock::now();
    added = s->observe(viewpoint);
    times->observe_ms.push_back(ms(t, Clock::now()));
  };
  const auto plain_update = [&] {
    const auto t = Clock::now();
    plain_added = plain->observe(viewpoint);
    times->plain_ms.push_back(ms(t, Clock::now()));
  };
  if (step % 2) {
    plain_update();
    packed();
  } else {
    packed();
    plain_update();
  }
  if (plain_added != added) {
    std::cerr << "bench_runtime: the plain-CSR update adds " << plain_added << " cells, "
              << "the packed one " << added << "\n";
    return false;
  }
  return true;
}

/// A viewpoint_time search of up to 300 decisions from `pose`; every decision and update is
/// timed into *times. Returns false (after saying why) when two methods disagree.
bool simulateSearch(const Bundle& b, Pose2 pose, SearchState* s, PlainState* plain,
                    SearchTimes* times) {
  const RobotOptions r;
  for (int step = 0; step < 300; ++step) {
    const auto t0 = Clock::now();
    const TravelTimes tt = travelTimes(b, pose);
    const auto t1 = Clock::now();
    const Decision full = decide(b, *s, tt, pose, Policy::kViewpointTime, r);
    const auto t1b = Clock::now();
    // The runtime's own (plan, sim, the ROS node): the search stopped once nothing farther
    // can win.
    TravelTimes part;
    const Decision d = decideNearestFirst(b, *s, pose, r, {}, &part);
    const auto t2 = Clock::now();
    if (d.viewpoint != full.viewpoint || d.score != full.score || d.time_s != full.time_s) {
      std::cerr << "bench_runtime: the nearest-first decision differs from the full one\n";
      return false;
    }
    times->full_ms.push_back(ms(t0, t1b));
    if (d.viewpoint < 0) break;
    // The previous method on the same state, checked to decide the same.
    if (!timePreviousMethod(b, *s, tt, pose, r, d, &times->previous_ms)) return false;
    if (!timeUpdates(step, d.viewpoint, s, plain, times)) return false;
    times->travel_ms.push_back(ms(t0, t1));
    times->decide_ms.push_back(ms(t1b, t2));
    const int64_t p = d.viewpoint / b.orientations;
    pose = Pose2{b.positions[p][0], b.positions[p][1], b.yaw_rad[d.viewpoint % b.orientations]};
  }
  return true;
}

/// The update's inner loop alone: every row of Vᵀ decoded and its viewpoints' counts
/// decremented, packed and plain, the fastest of 7 passes each (ns per entry, into *pass_packed
/// and *pass_plain). Returns false (after saying so) if the two passes disagree.
bool vtPassRates(const Bundle& b, const PlainState& plain, double* pass_packed,
                 double* pass_plain) {
  std::vector<int32_t> counts(static_cast<size_t>(b.viewpoints()), 0);
  const PackedRows vt = b.visibilityT();
  const double n = std::max<double>(1, static_cast<double>(plain.vt.nnz()));
  for (int pass = 0; pass < 7; ++pass) {
    auto t = Clock::now();
    for (int64_t c = 0; c < vt.rows(); ++c) vt.forEach(c, [&](int32_t v) { --counts[v]; });
    *pass_packed = std::min(*pass_packed, 1e6 * ms(t, Clock::now()) / n);
    t = Clock::now();
    for (int64_t c = 0; c < plain.vt.rows; ++c)
      for (int64_t k = plain.vt.indptr[c]; k < plain.vt.indptr[c + 1]; ++k)
        --counts[plain.vt.indices[k]];
    *pass_plain = std::min(*pass_plain, 1e6 * ms(t, Clock::now()) / n);
  }
  if (counts[0] != -14 * static_cast<int32_t>(plain.v.indptr[1] - plain.v.indptr[0])) {
    std::cerr << "bench_runtime: the two passes over Vᵀ disagree\n";
    return false;
  }
  return true;
}

/// Benchmarks the bundle at `path` and prints its table row; returns false (after saying why)
/// when a check fails.
bool benchBundle(const char* path) {
  const Bundle b = Bundle::load(path);
  SearchState s(b);
  PlainState plain(b);
  SearchTimes t;
  if (!simulateSearch(b, startPose(b), &s, &plain, &t)) return false;
  for (int64_t v = 0; v < b.viewpoints(); ++v)
    if (plain.new_area[v] != s.newArea(v)) {
      std::cerr << "bench_runtime: NewA of viewpoint " << v << " differs between layouts\n";
      return false;
    }
  const double packed_mib = (b.visibility().byteSize() + b.visibilityT().byteSize()) / 1048576.0;
  const double plain_mib = (PlainState::bytes(plain.v) + PlainState::bytes(plain.vt)) / 1048576.0;
  // What decoding the packed rows costs a search: its updates' extra time over the plain
  // ones', against the time of its decisions.
  const auto sum = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0);
  };
  const double decoding = (sum(t.observe_ms) - sum(t.plain_ms)) / sum(t.decide_ms);
  double pass_packed = INFINITY, pass_plain = INFINITY;
  if (!vtPassRates(b, plain, &pass_packed, &pass_plain)) return false;
  std::cout << std::fixed << std::setprecision(2) << "| "
            << std::filesystem::path(path).filename().string() << " | "
            << b.grid_width * b.grid_height << " | " << b.viewpoints() << " | " << b.cells()
            << " | " << plain.v.nnz() << " | " << pct(t.decide_ms, 0.5) << " / "
            << pct(t.decide_ms, 0.99) << " | " << pct(t.full_ms, 0.5) << " ("
            << pct(t.travel_ms, 0.5) << ") | " << pct(t.previous_ms, 0.5) << " | "
            << pct(t.previous_ms, 0.5) / pct(t.decide_ms, 0.5) << "x | " << std::setprecision(3)
            << pct(t.observe_ms, 0.5) << " / " << pct(t.observe_ms, 0.99) << " | "
            << pct(t.plain_ms, 0.5) << " | " << std::setprecision(1) << 100 * decoding << "% | "
            << std::setprecision(2) << pass_packed << " / " << pass_plain << " | "
            << std::setprecision(1) << packed_mib << " / " << plain_mib << " ("
            << 100 * packed_mib / plain_mib << "%) | " << t.decide_ms.size() << " | "
            << std::setprecision(1) << folderBytes(path) / 1048576.0 << " | " << peakMiB()
            << " |\n";
  return true;
}
/// expected_time's replans (issue 31) along its own search with the ideal sensor, and at each
/// of the same states the viewpoint_time decision (the paper's, SearchSession::next): one core.
bool benchReplan(const char* path) {
  const Bundle b = Bundle::load(path);
  SessionOptions o;
  o.policy = Policy::kExpectedTime;
  SearchSession session(b, o);
  const auto t0 = Clock::now();
  const KeyViews& keys = session.expectedTimePlanner().keyViews();
  const double build_s = ms(t0, Clock::now()) / 1000;
  std::vector<double> replan_ms, greedy_ms;
  Pose2 pose = startPose(b);
  for (int step = 0; step < 300; ++step) {
    auto a = Clock::now();
    const Plan p = session.next(pose);
    replan_ms.push_back(ms(a, Clock::now()));
    a = Clock::now();
    const Plan g = session.next(pose, Policy::kViewpointTime);
    greedy_ms.push_back(ms(a, Clock::now()));
    if (p.done()) break;
    session.taken(p.decision.viewpoint);
    pose = p.view;
  }
  std::cout << std::fixed << std::setprecision(2) << "| "
            << std::filesystem::path(path).filename().string() << " | " << b.viewpoints() << " | "
            << keys.views.size() << " (" << keys.spread << " spread) | " << build_s << " | "
            << pct(replan_ms, 0.5) << " / " << pct(replan_ms, 0.99) << " | " << pct(greedy_ms, 0.5)
            << " / " << pct(greedy_ms, 0.99) << " | " << pct(replan_ms, 0.5) / pct(greedy_ms, 0.5)
            << "x | " << replan_ms.size() << " |\n";
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_runtime BUNDLE...\n";
    return 2;
  }
  std::cout << "| bundle | grid cells | viewpoints | cells | V nnz | decision p50 / p99 ms | "
               "full grid: travelTimes + decide p50 ms (its travel part) | "
               "previous method p50 ms (heap Dijkstra + per-viewpoint scoring) | ratio | "
               "observation p50 / p99 ms | plain-CSR observation p50 ms | "
               "decoding's cost: (Σ updates − Σ plain updates) / Σ decisions | "
               "Vᵀ pass ns per entry: packed / plain | V + Vᵀ MiB: packed / plain CSR | "
               "decisions | bundle .npy MiB | peak RSS MiB |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  try {
    for (int i = 1; i < argc; ++i)
      if (!benchBundle(argv[i])) return 1;
    std::cout << "\n| bundle | viewpoints | key views | key views + travel table s | "
                 "expected_time replan p50 / p99 ms | viewpoint_time decision p50 / p99 ms (same "
                 "states) | ratio p50 | decisions |\n|---|---|---|---|---|---|---|---|\n";
    for (int i = 1; i < argc; ++i)
      if (!benchReplan(argv[i])) return 1;
  } catch (const Error& e) {
    std::cerr << "bench_runtime: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
