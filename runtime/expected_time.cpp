// The expected_time policy over a bundle (expected_time.h): key views, their travel table, and
// each decision's min-latency instance.
#include "vantage/runtime/expected_time.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <queue>
#include <random>
#include <unordered_map>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/runtime/prior.h"

namespace vantage {

namespace {
constexpr double kNoPath = std::numeric_limits<double>::infinity();
}

bool KeyViewOptions::isValid(std::string* error) const {
  std::string e;
  if (randomized_covers < 0 || randomized_covers > 64)
    e = "randomized_covers must be in 0..64";
  else if (!(randomization >= 0 && randomization < 1))
    e = "randomization must be in [0, 1)";
  else if (min_new_cells < 1 || min_new_cells > 1000000)
    e = "min_new_cells must be in 1..1e6";
  else if (!(spacing_m >= 0 && spacing_m <= 100))
    e = "spacing_m must be in [0, 100] m (0: no spread views)";
  else if (max_views < 1 || max_views > 4000)
    e = "max_views must be in 1..4000 (the travel table is max_views²)";
  if (error) *error = e;
  return e.empty();
}

bool ExpectedTimeOptions::isValid(std::string* error) const {
  std::string why;
  if (!keys.isValid(&why)) {
    if (error) *error = "expected_time.keys." + why;
    return false;
  }
  if (!search.isValid(&why)) {
    if (error) *error = "expected_time.search." + why;
    return false;
  }
  if (error) error->clear();
  return true;
}

namespace {

/// Orientations whose cells another orientation of the same position sees as well (the lower
/// index kept of equals): never better as a view, whatever has been explored.
std::vector<uint8_t> dominatedViews(const Bundle& b, int64_t* count) {
  const PackedRows v = b.visibility();
  std::vector<uint8_t> dominated(static_cast<size_t>(b.viewpoints()), 0);
  const int k = b.orientations;
  std::vector<std::vector<int32_t>> rows(static_cast<size_t>(k));
  for (int64_t p = 0; p < static_cast<int64_t>(b.positions.size()); ++p) {
    for (int o = 0; o < k; ++o) rows[o] = v.row(b.viewIndex(p, o));
    for (int o = 0; o < k; ++o) {
      if (rows[o].empty()) {
        dominated[b.viewIndex(p, o)] = 1;
        continue;
      }
      for (int q = 0; q < k && !dominated[b.viewIndex(p, o)]; ++q) {
        if (q == o || dominated[b.viewIndex(p, q)] || rows[q].size() < rows[o].size()) continue;
        if (rows[q].size() == rows[o].size() && q > o) continue;  // equals: the lower index stays
        if (std::includes(rows[q].begin(), rows[q].end(), rows[o].begin(), rows[o].end()))
          dominated[b.viewIndex(p, o)] = 1;
      }
    }
  }
  *count = std::count(dominated.begin(), dominated.end(), uint8_t{1});
  return dominated;
}

/// Lazy greedy weighted set cover of the prior mass: the view of most new mass (scaled by
/// `factor`, fixed per view) while it adds at least min_new_cells cells with mass.
std::vector<int64_t> greedyCover(const Bundle& b, const std::vector<double>& prior,
                                 const std::vector<uint8_t>& dominated,
                                 const std::vector<float>& factor, int min_new_cells) {
  const PackedRows v = b.visibility();
  std::vector<uint8_t> covered(prior.size(), 0);
  const auto gain = [&](int64_t vp, int64_t* cells) {
    double g = 0;
    *cells = 0;
    v.forEach(vp, [&](int32_t c) {
      if (!covered[c] && prior[c] > 0) {
        g += prior[c];
        ++*cells;
      }
    });
    return g * (factor.empty() ? 1.0 : factor[static_cast<size_t>(vp)]);
  };
  std::priority_queue<std::pair<double, int64_t>> heap;  // (gain bound, −viewpoint)
  for (int64_t vp = 0; vp < b.viewpoints(); ++vp) {
    if (dominated[vp]) continue;
    int64_t cells = 0;
    const double g = gain(vp, &cells);
    if (cells >= min_new_cells) heap.push({g, -vp});
  }
  std::vector<int64_t> cover;
  while (!heap.empty()) {
    const int64_t vp = -heap.top().second;
    heap.pop();
    int64_t cells = 0;
    const double g = gain(vp, &cells);
    if (cells < min_new_cells) continue;
    if (!heap.empty() && g < heap.top().first) {
      heap.push({g, -vp});  // no longer the best: back with its true gain
      continue;
    }
    cover.push_back(vp);
    v.forEach(vp, [&](int32_t c) { covered[c] = 1; });
  }
  return cover;
}

}  // namespace

KeyViews selectKeyViews(const Bundle& b, const std::vector<double>& prior, const RobotOptions& r,
                        const KeyViewOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why = checkPrior(b, prior);
  if (!why.empty()) throw Error("prior " + why, {"prior"});
  if (!o.isValid(&why)) throw Error("expected_time.keys." + why);
  if (!r.isValid(&why)) throw Error("robot: " + why);
  KeyViews k;
  const std::vector<uint8_t> dominated = dominatedViews(b, &k.dominated);
  // The greedy cover first, then randomised ones: their union, in that order, up to max_views.
  std::vector<int64_t> chosen;
  std::vector<uint8_t> in(static_cast<size_t>(b.viewpoints()), 0);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<float> u(static_cast<float>(1 - o.randomization), 1.0f);
  for (int c = 0; c <= o.randomized_covers; ++c) {
    std::vector<float> factor;
    if (c > 0) {
      factor.resize(static_cast<size_t>(b.viewpoints()));
      for (float& f : factor) f = u(rng);
    }
    ++k.covers;
    for (const int64_t vp : greedyCover(b, prior, dominated, factor, o.min_new_cells))
      if (!in[vp] && static_cast<int>(chosen.size()) < o.max_views) {
        in[vp] = 1;
        chosen.push_back(vp);
      }
  }
  // The spread layer: per block of the viewpoint grid, its view of most mass, the blocks of most
  // mass first while there is room.
  if (o.spacing_m > 0) {
    const PackedRows v = b.visibility();
    const int per = std::max(1, static_cast<int>(std::lround(o.spacing_m / b.stride_m)));
    const int bw = (b.grid_width + per - 1) / per;
    std::map<int64_t, std::pair<double, int64_t>> best;  // block → (mass, viewpoint)
    for (int64_t vp = 0; vp < b.viewpoints(); ++vp) {
      if (dominated[vp] || in[vp]) continue;
      double mass = 0;
      int64_t cells = 0;
      v.forEach(vp, [&](int32_t c) {
        if (prior[c] > 0) {
          mass += prior[c];
          ++cells;
        }
      });
      if (cells < o.min_new_cells) continue;
      const int32_t g = b.cell_of_position[static_cast<size_t>(b.positionOf(vp))];
      const int64_t block =
          static_cast<int64_t>(g / b.grid_width / per) * bw + g % b.grid_width / per;
      auto it = best.find(block);
      if (it == best.end() || mass > it->second.first) best[block] = {mass, vp};
    }
    std::vector<std::pair<double, int64_t>> spread;
    for (const auto& [block, mv] : best) spread.push_back({-mv.first, mv.second});
    std::sort(spread.begin(), spread.end());
    for (const auto& [m, vp] : spread) {
      if (static_cast<int>(chosen.size()) >= o.max_views) break;
      in[vp] = 1;
      chosen.push_back(vp);
      ++k.spread;
    }
  }
  std::sort(chosen.begin(), chosen.end());
  k.views = chosen;
  // Covered share of the mass some viewpoint sees.
  const PackedRows vt = b.visibilityT();
  double seen = 0, keyed = 0;
  for (int64_t c = 0; c < b.cells(); ++c) {
    if (prior[c] <= 0 || vt.count(c) == 0) continue;
    seen += prior[c];
    if (vt.any(c, [&](int32_t vp) { return in[vp] != 0; })) keyed += prior[c];
  }
  k.covered_share = seen > 0 ? keyed / seen : 0;
  // The travel table: one Dijkstra per key position.
  const size_t n = k.views.size();
  k.travel_s.assign(n * n, kNoPath);
  std::map<int64_t, std::vector<size_t>> by_position;
  for (size_t j = 0; j < n; ++j) by_position[b.positionOf(k.views[j])].push_back(j);
  for (const auto& [position, from] : by_position) {
    const Pose2 at = b.viewPose(k.views[from.front()]);
    const TravelTimes tt = travelTimes(b, at);
    for (const size_t j : from) {
      const Pose2 pj = b.viewPose(k.views[j]);
      for (size_t m = 0; m < n; ++m)
        k.travel_s[j * n + m] = viewpointTime(b, tt, pj, k.views[m], r, b.viewTilt(k.views[j]));
    }
  }
  k.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return k;
}

ExpectedTimePlanner::ExpectedTimePlanner(const Bundle& b, std::vector<double> prior,
                                         const RobotOptions& r, ExpectedTimeOptions o)
    : b_(&b), prior_(std::move(prior)), r_(r), o_(std::move(o)) {
  std::string why;
  if (!o_.isValid(&why)) throw Error(why);
  keys_ = selectKeyViews(b, prior_, r_, o_.keys);
  key_of_.assign(static_cast<size_t>(b.viewpoints()), -1);
  for (size_t j = 0; j < keys_.views.size(); ++j)
    key_of_[static_cast<size_t>(keys_.views[j])] = static_cast<int32_t>(j);
}

LatencyProblem ExpectedTimePlanner::problem(const SearchState& s, const TravelTimes& tt,
                                            const Pose2& robot, const DecideOptions& d,
                                            std::vector<int64_t>* views, double* reachable_mass,
                                            int64_t extra, const TravelTimes* extra_tt) const {
  const Bundle& b = *b_;
  std::vector<int64_t> banned(d.blacklist.begin(), d.blacklist.end());
  std::sort(banned.begin(), banned.end());
  // Positions reachable from the robot and inside the region; their hash with the blacklist's.
  std::vector<uint8_t> position_ok(b.positions.size(), 0);
  uint64_t key = 1469598103934665603ull;
  const auto mix = [&](uint64_t x) { key = (key ^ x) * 1099511628211ull; };
  for (size_t p = 0; p < b.positions.size(); ++p) {
    position_ok[p] =
        std::isfinite(tt.distance_m[b.cell_of_position[p]]) &&
        (d.region.size() < 3 || insidePolygon(d.region, b.positions[p][0], b.positions[p][1]));
    if (position_ok[p]) mix(p);
  }
  const auto allowed = [&](int64_t v) {
    return position_ok[static_cast<size_t>(b.positionOf(v))] &&
           !std::binary_search(banned.begin(), banned.end(), v);
  };
  // The allowed key views that see unexplored mass; each cell's list of them (atoms: equal lists).
  const PackedRows v = b.visibility();
  std::vector<size_t> keys;
  std::vector<std::vector<int32_t>> seen_by(static_cast<size_t>(b.cells()));
  // View vp joins the instance as `key` when it sees unexplored mass (else nothing was pushed
  // under its index).
  const auto add = [&](int64_t vp, size_t key) {
    const auto index = static_cast<int32_t>(keys.size());
    bool any = false;
    v.forEach(vp, [&](int32_t c) {
      if (s.explored(c) || prior_[c] <= 0) return;
      seen_by[c].push_back(index);
      any = true;
    });
    if (any) keys.push_back(key);
  };
  for (size_t j = 0; j < keys_.views.size(); ++j)
    if (allowed(keys_.views[j])) add(keys_.views[j], j);
  // A view that is not a key view (today's greedy choice), last, with its own travel times.
  const size_t kExtra = keys_.views.size();
  if (extra >= 0 && extra_tt && allowed(extra)) add(extra, kExtra);
  const auto viewOf = [&](size_t key) { return key == kExtra ? extra : keys_.views[key]; };
  // τ(a → b) when one of them is the extra view: its travel times give the (symmetric) path.
  const auto leg = [&](size_t a, size_t bk) {
    if (a != kExtra && bk != kExtra) return keys_.time(a, bk);
    const int64_t from = viewOf(a), to = viewOf(bk);
    const int64_t other = a == kExtra ? to : from;
    const double dist = extra_tt->distance_m[b.cell_of_position[b.positionOf(other)]];
    const double turn =
        std::abs(std::remainder(b.viewPose(to).yaw_rad - b.viewPose(from).yaw_rad, 2 * M_PI));
    const double tilt = std::abs(b.viewTilt(to) - b.viewTilt(from));
    return dist / r_.v_lin_mps + std::max(turn / r_.omega_radps, tilt / r_.tilt_radps) +
           r_.t_dwell_s;
  };
  LatencyProblem p;
  const size_t n = keys.size();
  p.view_atoms.resize(n);
  std::map<std::vector<int32_t>, int32_t> atom_of;
  if (reach_count_.empty() || key != reach_key_) {
    // V's rows of the reachable positions' views (on a map of many rooms, a fraction of V).
    reach_count_.assign(static_cast<size_t>(b.cells()), 0);
    for (size_t pos = 0; pos < b.positions.size(); ++pos)
      if (position_ok[pos])
        for (int o = 0; o < b.orientations; ++o)
          v.forEach(static_cast<int64_t>(pos) * b.orientations + o,
                    [&](int32_t c) { ++reach_count_[c]; });
    reach_key_ = key;
  }
  // The blacklisted views among them (the blacklist grows as views are given up): their cells.
  std::unordered_map<int32_t, int32_t> banned_seeing;
  for (size_t k = 0; k < banned.size(); ++k) {
    const int64_t vp = banned[k];
    if (vp < 0 || vp >= b.viewpoints() || (k > 0 && banned[k - 1] == vp) ||
        !position_ok[static_cast<size_t>(b.positionOf(vp))])
      continue;
    v.forEach(vp, [&](int32_t c) { ++banned_seeing[c]; });
  }
  const auto seenReachable = [&](int32_t c) {
    const auto it = banned_seeing.find(c);
    return reach_count_[c] - (it == banned_seeing.end() ? 0 : it->second) > 0;
  };
  double reachable = 0;
  for (int64_t c = 0; c < b.cells(); ++c) {
    if (s.explored(c) || prior_[c] <= 0) continue;
    if (seen_by[c].empty()) {
      // Mass no key view sees: in the instance as residual when some allowed viewpoint sees it.
      if (seenReachable(static_cast<int32_t>(c))) {
        p.residual_mass += prior_[c];
        reachable += prior_[c];
      }
      continue;
    }
    reachable += prior_[c];
    const auto [it, fresh] = atom_of.emplace(seen_by[c], static_cast<int32_t>(p.atom_mass.size()));
    if (fresh) {
      p.atom_mass.push_back(0);
      for (const int32_t k : seen_by[c]) p.view_atoms[k].push_back(it->second);
    }
    p.atom_mass[it->second] += prior_[c];
  }
  p.start_time.resize(n);
  p.travel.resize(n * n);
  for (size_t j = 0; j < n; ++j) {
    p.start_time[j] = viewpointTime(b, tt, robot, viewOf(keys[j]), r_, d.camera_tilt_rad);
    for (size_t m = 0; m < n; ++m) p.travel[j * n + m] = leg(keys[j], keys[m]);
  }
  if (views) {
    views->clear();
    for (const size_t j : keys) views->push_back(viewOf(j));
  }
  if (reachable_mass) *reachable_mass = reachable;
  return p;
}

ExpectedTimePlan ExpectedTimePlanner::plan(const SearchState& s, const TravelTimes& tt,
                                           const Pose2& robot, const DecideOptions& d,
                                           const std::vector<int64_t>& previous) const {
  const Bundle& b = *b_;
  ExpectedTimePlan out;
  for (int64_t c = 0; c < b.cells(); ++c)
    if (!s.explored(c)) out.unseen_mass += prior_[c];
  // Today's greedy choice (viewpoint_time) joins the key views when it is not one, so that a
  // first view the key views lack can still be taken (and the plan is never blind to it).
  const Decision greedy = decide(b, s, tt, robot, Policy::kViewpointTime, r_, d);
  TravelTimes greedy_tt;
  int64_t extra = -1;
  if (greedy.viewpoint >= 0 && key_of_[static_cast<size_t>(greedy.viewpoint)] < 0) {
    extra = greedy.viewpoint;
    greedy_tt = travelTimes(b, b.viewPose(extra));
  }
  std::vector<int64_t> views;
  const LatencyProblem p = problem(s, tt, robot, d, &views, &out.reachable_mass, extra, &greedy_tt);
  // The previous plan in this instance's indices.
  std::vector<int32_t> warm;
  for (const int64_t vp : previous) {
    const auto it = std::find(views.begin(), views.end(), vp);
    if (it != views.end()) warm.push_back(static_cast<int32_t>(it - views.begin()));
  }
  out.search = planLatency(p, o_.search, warm);
  if (out.search.order.empty() || !std::isfinite(out.search.cost)) {
    // No key view sees unexplored mass: the rest of the area by the paper's rule.
    out.fallback = true;
    out.decision = greedy;
    return out;
  }
  for (const int32_t k : out.search.order) out.sequence.push_back(views[k]);
  const double mass = p.totalMass();
  out.expected_time_s = mass > 0 ? out.search.cost / mass : 0;
  Decision& dec = out.decision;
  dec.viewpoint = out.sequence.front();
  dec.score = out.expected_time_s;
  dec.new_area_m2 = s.newArea(dec.viewpoint) * b.cellArea();
  dec.time_s = p.start_time[out.search.order.front()];
  dec.path_m = tt.distance_m[b.cell_of_position[b.positionOf(dec.viewpoint)]];
  return out;
}

}  // namespace vantage
