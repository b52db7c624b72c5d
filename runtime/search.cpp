#include "vantage/runtime/search.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "vantage/core/error.h"
#include "vantage/core/sparse.h"

namespace vantage {

bool RobotOptions::isValid(std::string* error) const {
  std::string e;
  // Upper bounds far above any robot: they keep every time finite and meaningful.
  if (!(v_lin_mps > 0 && v_lin_mps <= 100))
    e = "v_lin_mps must be in (0, 100] m/s";
  else if (!(omega_radps > 0 && omega_radps <= 100))
    e = "omega_radps must be in (0, 100] rad/s";
  else if (!(t_dwell_s > 0 && t_dwell_s <= 3600))
    e = "t_dwell_s must be in (0, 3600] s (it keeps 1/t finite at the robot's own cell)";
  else if (!(tilt_radps > 0 && tilt_radps <= 100))
    e = "tilt_radps must be in (0, 100] rad/s";
  if (error) *error = e;
  return e.empty();
}

std::vector<int32_t> TravelTimes::path(int32_t cell) const {
  std::vector<int32_t> p;
  if (cell < 0 || !std::isfinite(distance_m[cell])) return p;
  for (int32_t c = cell; c >= 0; c = previous[c]) p.push_back(c);
  std::reverse(p.begin(), p.end());
  return p;
}

namespace {

/// The robot's grid cell, which must be navigable.
int32_t startCell(const Bundle& b, const Pose2& robot) {
  const int32_t start = b.cellAt(robot.x_m, robot.y_m);
  std::ostringstream pose;
  pose << "(" << robot.x_m << ", " << robot.y_m << ")";
  if (start < 0)
    throw Error("pose " + pose.str() + " is off the map (viewpoint grid x " +
                std::to_string(b.origin_x_m) + " .. " +
                std::to_string(b.origin_x_m + b.grid_width * b.stride_m) + ", y " +
                std::to_string(b.origin_y_m) + " .. " +
                std::to_string(b.origin_y_m + b.grid_height * b.stride_m) + ")");
  if (b.position_of_cell[start] < 0) {
    // Hint: the nearest navigable cell.
    double best = 1e300;
    std::array<float, 2> near{0, 0};
    for (const auto& p : b.positions) {
      const double d = std::hypot(p[0] - robot.x_m, p[1] - robot.y_m);
      if (d < best) {
        best = d;
        near = p;
      }
    }
    std::ostringstream m;
    m << "pose " << pose.str()
      << " is not navigable (inside an obstacle, within the robot radius of one, "
      << "or in unknown space); the nearest navigable viewpoint is at (" << near[0] << ", "
      << near[1] << ")";
    throw Error(m.str());
  }
  return start;
}

/// Dijkstra from `start` into *t; `settle(cell, distance)` is called as each cell's distance
/// becomes final, in order of distance, and ends the search early by returning false. Cells not
/// settled then are left at +inf.
template <typename Settle>
void shortestPaths(const Bundle& b, int32_t start, TravelTimes* out, Settle&& settle) {
  TravelTimes& t = *out;
  const int W = b.grid_width, H = b.grid_height;
  t.start_cell = start;
  t.distance_m.assign(static_cast<size_t>(W) * H, std::numeric_limits<double>::infinity());
  t.previous.assign(static_cast<size_t>(W) * H, -1);
  // The grid with a border of blocked cells: no bounds test per neighbour.
  const int PW = W + 2;
  std::vector<uint8_t> free(static_cast<size_t>(PW) * (H + 2), 0);
  for (int w = 0; w < H; ++w)
    for (int u = 0; u < W; ++u)
      free[static_cast<size_t>(w + 1) * PW + u + 1] = b.position_of_cell[w * W + u] >= 0;
  // Dijkstra with two FIFO queues, one per edge length (straight, diagonal) instead of a heap:
  // cells are settled in order of distance, so what is pushed onto each queue (a settled distance
  // plus that queue's one length) never decreases, and the smaller of the two fronts is the
  // nearest unsettled cell. The same relaxations in the same arithmetic as a heap's: the same
  // distances, in O(1) a step.
  struct Item {
    double d;
    int32_t cell;
  };
  std::vector<Item> straight, diagonal;
  straight.reserve(static_cast<size_t>(W) * H / 2 + 16);
  diagonal.reserve(static_cast<size_t>(W) * H / 2 + 16);
  size_t si = 0, di = 0;
  std::vector<uint8_t> settled(static_cast<size_t>(W) * H, 0);
  t.distance_m[start] = 0;
  straight.push_back({0, start});
  const double diag = b.stride_m * std::sqrt(2.0);
  constexpr int kDu[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDw[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (si < straight.size() || di < diagonal.size()) {
    const bool take_straight =
        di == diagonal.size() || (si < straight.size() && straight[si].d <= diagonal[di].d);
    const Item it = take_straight ? straight[si++] : diagonal[di++];
    const double d = it.d;
    const int32_t c = it.cell;
    if (d > t.distance_m[c] || settled[c]) continue;
    if (!settle(c, d)) {
      // Stopped: what is not settled yet (the queues' cells, and cells at the same distance as
      // the one popped now, settled or not) is forgotten, so no tentative distance is read.
      // Cells at exactly the popped distance that were settled before it keep theirs.
      for (size_t n = 0; n < t.distance_m.size(); ++n)
        if (t.distance_m[n] > d || (t.distance_m[n] == d && !settled[n])) {
          t.distance_m[n] = std::numeric_limits<double>::infinity();
          t.previous[n] = -1;
        }
      return;
    }
    settled[c] = 1;
    const int u = c % W, w = c / W;
    const size_t pc = static_cast<size_t>(w + 1) * PW + u + 1;
    for (int k = 0; k < 8; ++k) {
      const int du = kDu[k], dw = kDw[k];
      if (!free[pc + dw * PW + du]) continue;
      // No corner cutting: a diagonal step needs both side cells free.
      if (k >= 4 && (!free[pc + du] || !free[pc + dw * PW])) continue;
      const int32_t n = (w + dw) * W + (u + du);
      const double nd = d + (k >= 4 ? diag : b.stride_m);
      if (nd < t.distance_m[n]) {
        t.distance_m[n] = nd;
        t.previous[n] = c;
        (k >= 4 ? diagonal : straight).push_back({nd, n});
      }
    }
  }
}

}  // namespace

TravelTimes travelTimes(const Bundle& b, const Pose2& robot) {
  TravelTimes t;
  shortestPaths(b, startCell(b, robot), &t, [](int32_t, double) { return true; });
  return t;
}

double viewpointTime(const Bundle& b, const TravelTimes& tt, const Pose2& robot, int64_t vp,
                     const RobotOptions& r, double camera_tilt_rad) {
  const int64_t p = b.positionOf(vp);
  const int o = b.orientationOf(vp);
  const double d = tt.distance_m[b.cell_of_position[p]];
  const double turn = std::abs(std::remainder(b.yaw_rad[o] - robot.yaw_rad, 2 * M_PI));
  const double tilt = std::abs(b.tilt_rad[o] - camera_tilt_rad);
  return d / r.v_lin_mps + std::max(turn / r.omega_radps, tilt / r.tilt_radps) + r.t_dwell_s;
}

SearchState::SearchState(const Bundle& b) : b_(&b), v_(b.visibility()), vt_(b.visibilityT()) {
  explored_.assign(static_cast<size_t>(b.cells()), 0);
  new_area_.resize(static_cast<size_t>(b.viewpoints()));
  for (int64_t vp = 0; vp < b.viewpoints(); ++vp)
    new_area_[vp] = static_cast<int32_t>(v_.count(vp));
}

bool SearchState::explore(int64_t cell) {
  if (explored_[cell]) return false;
  explored_[cell] = 1;
  ++explored_count_;
  int32_t* new_area = new_area_.data();
  vt_.forEach(cell, [new_area](int32_t v) { --new_area[v]; });
  return true;
}

int64_t SearchState::observe(int64_t viewpoint) {
  int64_t added = 0;
  v_.forEach(viewpoint, [&](int32_t c) { added += explore(c); });
  return added;
}

std::vector<int32_t> SearchState::recomputeNewArea() const {
  std::vector<double> unexplored(explored_.size());
  for (size_t c = 0; c < explored_.size(); ++c) unexplored[c] = explored_[c] ? 0.0 : 1.0;
  const CsrPattern v = unpackPattern(b_->visibility());
  const std::vector<double> y =
      multiplyPattern(v.rows, v.cols, v.indptr.data(), v.indices.data(), unexplored);
  std::vector<int32_t> out(y.size());
  for (size_t v = 0; v < y.size(); ++v) out[v] = static_cast<int32_t>(std::lround(y[v]));
  return out;
}

void SearchState::setExploredMask(const std::vector<uint8_t>& mask) {
  if (mask.size() != explored_.size())
    throw Error("explored mask has " + std::to_string(mask.size()) + " cells, the bundle has " +
                std::to_string(explored_.size()) + "; was it written for another bundle?");
  for (size_t c = 0; c < mask.size(); ++c)
    if (mask[c]) explore(static_cast<int64_t>(c));
}

Policy parsePolicy(const std::string& name) {
  if (name == "viewpoint_time") return Policy::kViewpointTime;
  if (name == "viewpoint_only") return Policy::kViewpointOnly;
  if (name == "frontier") return Policy::kFrontier;
  if (name == "frontier_clusters") return Policy::kFrontierClusters;
  if (name == "expected_time") return Policy::kExpectedTime;
  throw Error("unknown policy '" + name +
              "' (use viewpoint_time, viewpoint_only, frontier, frontier_clusters or "
              "expected_time)");
}

const char* policyName(Policy p) {
  switch (p) {
    case Policy::kViewpointTime:
      return "viewpoint_time";
    case Policy::kViewpointOnly:
      return "viewpoint_only";
    case Policy::kFrontierClusters:
      return "frontier_clusters";
    case Policy::kExpectedTime:
      return "expected_time";
    default:
      return "frontier";
  }
}

bool FrontierOptions::isValid(std::string* error) const {
  std::string e;
  if (!(potential_scale >= 0) || !std::isfinite(potential_scale))
    e = "potential_scale must be finite and >= 0";
  else if (!(gain_scale >= 0) || !std::isfinite(gain_scale))
    e = "gain_scale must be finite and >= 0";
  else if (!(min_frontier_size_m >= 0) || !std::isfinite(min_frontier_size_m))
    e = "min_frontier_size_m must be finite and >= 0";
  if (error) *error = e;
  return e.empty();
}

namespace {
/// Container cells by their map-resolution grid key, for neighbour look-ups (the bake keeps one
/// surface cell per map column, so a key holds at most one cell).
class CellIndex {
 public:
  explicit CellIndex(const Bundle& b) : t_(b.targets.as<float>()), r_(b.resolution_m) {
    keyed_.resize(static_cast<size_t>(b.cells()));
    for (int64_t c = 0; c < b.cells(); ++c)
      keyed_[c] = {key(t_[4 * c], t_[4 * c + 1]), static_cast<int32_t>(c)};
    std::sort(keyed_.begin(), keyed_.end());
  }
  /// The cell (du, dv) map cells away from cell c, or -1 where there is no container cell.
  int32_t neighbour(int64_t c, int du, int dv) const {
    const int64_t k = key(t_[4 * c] + du * r_, t_[4 * c + 1] + dv * r_);
    auto it = std::lower_bound(keyed_.begin(), keyed_.end(), std::make_pair(k, int32_t{-1}));
    return it != keyed_.end() && it->first == k ? it->second : -1;
  }
  /// The container id of cell c (the 4th value of its target row).
  float container(int64_t c) const { return t_[4 * c + 3]; }

 private:
  int64_t key(double x, double y) const {
    return (static_cast<int64_t>(std::floor(y / r_)) << 32) +
           static_cast<int64_t>(std::floor(x / r_) + (1 << 30));
  }
  const float* t_;
  double r_;
  std::vector<std::pair<int64_t, int32_t>> keyed_;
};

/// Unexplored cells on the border of their container's unexplored area (the adapted frontiers).
std::vector<uint8_t> frontierCells(const Bundle& b, const SearchState& s, const CellIndex& idx) {
  const int64_t M = b.cells();
  std::vector<uint8_t> f(static_cast<size_t>(M), 0);
  for (int64_t c = 0; c < M; ++c) {
    if (s.explored(c)) continue;
    const int off[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& o : off) {
      const int32_t n = idx.neighbour(c, o[0], o[1]);
      if (n < 0 || s.explored(n) || idx.container(n) != idx.container(c)) {
        f[c] = 1;
        break;
      }
    }
  }
  return f;
}

/// The marked cells grouped by 8-connectivity on the map grid within one container (breadth
/// first, as explore_lite's buildNewFrontier); clusters by their first cell, cells ascending.
std::vector<std::vector<int32_t>> clusterCells(const std::vector<uint8_t>& marked,
                                               const CellIndex& idx) {
  std::vector<std::vector<int32_t>> clusters;
  std::vector<uint8_t> done(marked.size(), 0);
  std::vector<int32_t> queue;
  for (size_t seed = 0; seed < marked.size(); ++seed) {
    if (!marked[seed] || done[seed]) continue;
    done[seed] = 1;
    queue.assign(1, static_cast<int32_t>(seed));
    for (size_t q = 0; q < queue.size(); ++q) {
      const int32_t c = queue[q];
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          if (!du && !dv) continue;
          const int32_t n = idx.neighbour(c, du, dv);
          if (n < 0 || !marked[n] || done[n] || idx.container(n) != idx.container(c)) continue;
          done[n] = 1;
          queue.push_back(n);
        }
    }
    std::sort(queue.begin(), queue.end());
    clusters.push_back(queue);
  }
  return clusters;
}

/// Policy::kFrontierClusters over the viewpoints `eligible` marks (reachable, not blacklisted,
/// inside the region); a decision with viewpoint −1 when no eligible view sees a cluster.
Decision decideFrontierClusters(const Bundle& b, const SearchState& s, const TravelTimes& tt,
                                const Pose2& robot, const RobotOptions& r, double camera_tilt_rad,
                                const FrontierOptions& fo, const std::vector<uint8_t>& eligible) {
  const CellIndex idx(b);
  const PackedRows vt = b.visibilityT();
  auto path_m = [&](int64_t v) { return tt.distance_m[b.cell_of_position[b.positionOf(v)]]; };
  std::vector<std::vector<int32_t>> clusters = clusterCells(frontierCells(b, s, idx), idx);
  // Safety net, not in explore_lite: an unexplored cell that a reachable view sees can be walled
  // in by cells that none sees, and so never become a frontier cell. When no frontier is left in
  // view, the unexplored cells in view are clustered instead, so that the search ends only when
  // nothing reachable adds area, as the other policies do.
  auto in_view = [&](int32_t c) { return vt.any(c, [&](int32_t v) { return eligible[v] != 0; }); };
  const bool any_in_view = std::any_of(clusters.begin(), clusters.end(), [&](const auto& cl) {
    return std::any_of(cl.begin(), cl.end(), in_view);
  });
  if (!any_in_view) {
    std::vector<uint8_t> seen(static_cast<size_t>(b.cells()), 0);
    for (int64_t c = 0; c < b.cells(); ++c) seen[c] = !s.explored(c) && in_view(c);
    clusters = clusterCells(seen, idx);
  }

  // explore_lite's frontierCost. Its distance is the straight line from the robot to the nearest
  // frontier cell, which the robot can drive to in its free-space frontiers; a container cell is
  // never driven to but looked at from a standoff, often from the far side of a wall, so the
  // distance here is the robot's path (TravelTimes) to the nearest position with a view of
  // a cell of the cluster. (explore_lite also multiplies its distance, already in metres, by the
  // resolution; here both terms are in metres as its parameters are documented.)
  struct Candidate {
    double cost;
    bool small;
    size_t cluster;
  };
  std::vector<Candidate> candidates;
  for (size_t k = 0; k < clusters.size(); ++k) {
    double distance = std::numeric_limits<double>::infinity();
    for (int32_t c : clusters[k])
      vt.forEach(c, [&](int32_t v) {
        if (eligible[v]) distance = std::min(distance, path_m(v));
      });
    // No eligible view of it: dropped, as explore_lite blacklists a frontier it cannot reach.
    if (!std::isfinite(distance)) continue;
    const double size_m = clusters[k].size() * b.resolution_m;
    candidates.push_back({fo.potential_scale * distance - fo.gain_scale * size_m,
                          size_m < fo.min_frontier_size_m - 1e-9, k});
  }
  if (candidates.empty()) return {};
  // The cheapest cluster; those shorter than min_frontier_size_m only when no longer one is left.
  const Candidate& pick = *std::min_element(
      candidates.begin(), candidates.end(),
      [](const auto& x, const auto& y) { return x.small != y.small ? y.small : x.cost < y.cost; });
  // The goal: the eligible view that sees most of the cluster, then the quicker one.
  std::unordered_map<int64_t, int32_t> sees;
  for (int32_t c : clusters[pick.cluster])
    vt.forEach(c, [&](int32_t v) {
      if (eligible[v]) ++sees[v];
    });
  Decision best;
  int32_t most = 0;
  double quickest = std::numeric_limits<double>::infinity();
  for (const auto& [v, count] : sees) {
    const double t = viewpointTime(b, tt, robot, v, r, camera_tilt_rad);
    if (count > most ||
        (count == most && (t < quickest || (t == quickest && v < best.viewpoint)))) {
      most = count;
      quickest = t;
      best.viewpoint = v;
    }
  }
  best.score = -pick.cost;
  best.new_area_m2 = s.newArea(best.viewpoint) * b.cellArea();
  best.time_s = quickest;
  best.path_m = path_m(best.viewpoint);
  return best;
}
}  // namespace

std::vector<std::vector<int32_t>> frontierClusters(const Bundle& b, const SearchState& s) {
  const CellIndex idx(b);
  return clusterCells(frontierCells(b, s, idx), idx);
}

namespace {

/// What a decision scores each reachable position with, shared by decide (positions in index
/// order) and decideNearestFirst (positions in order of distance): the same views, scores and
/// ties either way.
class Scorer {
 public:
  Scorer(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
         const RobotOptions& r, const DecideOptions& d)
      : b_(b), s_(s), policy_(policy), r_(r), d_(d), remaining_(b.cells() - s.exploredCount()) {
    banned_.assign(static_cast<size_t>(b.viewpoints()), 0);
    for (int64_t v : d.blacklist)
      if (v >= 0 && v < b.viewpoints()) banned_[v] = 1;
    if (policy == Policy::kFrontier) {
      const std::vector<uint8_t> f = frontierCells(b, s, CellIndex(b));
      sees_frontier_.assign(banned_.size(), 0);
      const PackedRows vt = b.visibilityT();
      for (int64_t c = 0; c < b.cells(); ++c)
        if (f[c]) vt.forEach(c, [&](int32_t v) { sees_frontier_[v] = 1; });
    }
    // kFrontierClusters: reachable, not banned, inside the region.
    if (policy == Policy::kFrontierClusters) eligible_.assign(banned_.size(), 0);
    // viewpointTime's terms that depend on the orientation alone, once per decision: the time of
    // a view is d / v + turn[o] + t_dwell, the same arithmetic in the same order.
    turn_.resize(static_cast<size_t>(b.orientations));
    for (int o = 0; o < b.orientations; ++o) {
      const double yaw = std::abs(std::remainder(b.yaw_rad[o] - robot.yaw_rad, 2 * M_PI));
      const double tilt = std::abs(b.tilt_rad[o] - d.camera_tilt_rad);
      turn_[static_cast<size_t>(o)] = std::max(yaw / r.omega_radps, tilt / r.tilt_radps);
    }
    min_turn_ = *std::min_element(turn_.begin(), turn_.end());
  }

  int64_t remaining() const { return remaining_; }

  /// Scores position p's views, `path` metres from the robot.
  void position(int64_t p, double path) {
    if (d_.region.size() >= 3 && !insidePolygon(d_.region, b_.positions[p][0], b_.positions[p][1]))
      return;
    const int K = b_.orientations;
    const double drive = path / r_.v_lin_mps;
    for (int o = 0; o < K; ++o) {
      const int64_t v = b_.viewIndex(p, o);
      if (banned_[v]) continue;
      any_reachable_ = true;
      if (!eligible_.empty()) eligible_[v] = 1;
      const int32_t newa = s_.newArea(v);
      if (newa <= 0) continue;
      any_new_ = true;
      const double t = drive + turn_[static_cast<size_t>(o)] + r_.t_dwell_s;
      double score = 0;
      switch (policy_) {
        case Policy::kViewpointTime:
          score = static_cast<double>(newa) / remaining_ / t;
          break;
        case Policy::kViewpointOnly:
          score = newa;
          break;
        case Policy::kFrontier:
          if (!sees_frontier_[v]) continue;
          score = 1.0 / t;
          break;
        case Policy::kFrontierClusters:
          continue;  // chosen by cluster, in decide
        case Policy::kExpectedTime:
          continue;  // planned by a SearchSession (refused by decide)
      }
      // Ties: the quicker view, then the lower index (what a scan in index order keeps).
      if (score > best_score_ ||
          (score == best_score_ && (t < best_time_ || (t == best_time_ && v < best_)))) {
        best_score_ = score;
        best_time_ = t;
        best_ = v;
      }
    }
  }

  /// viewpoint_time: no view of a position `path` metres or more away can score better than
  /// the best so far (its time is at least path / v + the least turn + t_dwell, and its NewA at
  /// most the largest; floating-point rounding is monotone, so the bound is exact).
  bool nothingFartherWins(double path, double max_new_area) const {
    if (best_ < 0) return false;
    const double bound =
        max_new_area / remaining_ / (path / r_.v_lin_mps + min_turn_ + r_.t_dwell_s);
    return bound < best_score_;
  }

  /// The decision, with why there is none when nothing was found.
  Decision result(const TravelTimes& tt) const {
    Decision best;
    if (best_ < 0) {
      best.why_none = !any_reachable_ ? NoneReason::kNoViewpointReachable
                      : !any_new_     ? NoneReason::kNoNewArea
                                      : NoneReason::kNoFrontier;
      return best;
    }
    best.viewpoint = best_;
    best.score = best_score_;
    best.new_area_m2 = s_.newArea(best_) * b_.cellArea();
    best.time_s = best_time_;
    best.path_m = tt.distance_m[b_.cell_of_position[b_.positionOf(best_)]];
    return best;
  }

  bool anyNew() const { return any_new_; }
  const std::vector<uint8_t>& eligible() const { return eligible_; }

 private:
  const Bundle& b_;
  const SearchState& s_;
  Policy policy_;
  const RobotOptions& r_;
  const DecideOptions& d_;
  int64_t remaining_;
  std::vector<uint8_t> banned_, sees_frontier_, eligible_;
  std::vector<double> turn_;
  double min_turn_ = 0;
  bool any_reachable_ = false, any_new_ = false;
  double best_score_ = -1, best_time_ = 1e300;
  int64_t best_ = -1;
};

}  // namespace

Decision decide(const Bundle& b, const SearchState& s, const TravelTimes& tt, const Pose2& robot,
                Policy policy, const RobotOptions& r, const DecideOptions& d) {
  if (policy == Policy::kExpectedTime)
    throw Error(
        "expected_time plans over key views it keeps between decisions: ask a "
        "SearchSession (vantage plan, sim, the node and Python do)");
  if (b.cells() - s.exploredCount() == 0) {
    Decision none;
    none.why_none = NoneReason::kAllExplored;
    return none;
  }
  if (policy == Policy::kFrontierClusters) {
    std::string why;
    if (!d.frontier.isValid(&why)) throw Error("invalid frontier options: " + why);
  }
  Scorer scorer(b, s, robot, policy, r, d);
  const auto positions = static_cast<int64_t>(b.positions.size());
  for (int64_t p = 0; p < positions; ++p) {
    const double path = tt.distance_m[b.cell_of_position[p]];
    if (std::isfinite(path)) scorer.position(p, path);
  }
  if (policy == Policy::kFrontierClusters && scorer.anyNew()) {
    const Decision c = decideFrontierClusters(b, s, tt, robot, r, d.camera_tilt_rad, d.frontier,
                                              scorer.eligible());
    if (c.viewpoint >= 0) return c;
  }
  return scorer.result(tt);
}

Decision decideNearestFirst(const Bundle& b, const SearchState& s, const Pose2& robot,
                            const RobotOptions& r, const DecideOptions& d, TravelTimes* tt) {
  *tt = TravelTimes{};
  const int32_t start = startCell(b, robot);
  if (b.cells() - s.exploredCount() == 0) {
    shortestPaths(b, start, tt, [](int32_t, double) { return true; });
    Decision none;
    none.why_none = NoneReason::kAllExplored;
    return none;
  }
  Scorer scorer(b, s, robot, Policy::kViewpointTime, r, d);
  int32_t max_new_area = 0;
  for (int64_t v = 0; v < b.viewpoints(); ++v) max_new_area = std::max(max_new_area, s.newArea(v));
  const double most = max_new_area;
  shortestPaths(b, start, tt, [&](int32_t cell, double path) {
    if (scorer.nothingFartherWins(path, most)) return false;
    scorer.position(b.position_of_cell[cell], path);
    return true;
  });
  return scorer.result(*tt);
}

const char* noneReasonText(NoneReason r) {
  switch (r) {
    case NoneReason::kNone:
      return "";
    case NoneReason::kAllExplored:
      return "all container area has been explored";
    case NoneReason::kNoViewpointReachable:
      return "no viewpoint is reachable from the robot (outside the region or blacklisted)";
    case NoneReason::kNoNewArea:
      return "no reachable viewpoint sees unexplored container area";
    case NoneReason::kNoFrontier:
      return "no reachable viewpoint sees a frontier of unexplored area";
  }
  return "";
}

std::vector<int32_t> giveUpMissed(const Bundle& b, SearchState* s, int64_t viewpoint,
                                  std::vector<uint8_t>* misses, int give_up_after) {
  b.checkViewpoint(viewpoint);
  misses->resize(static_cast<size_t>(b.cells()), 0);
  std::vector<int32_t> given_up;
  b.visibility().forEach(viewpoint, [&](int32_t c) {
    uint8_t& m = (*misses)[static_cast<size_t>(c)];
    if (!s->explored(c) && m < 255 && ++m >= give_up_after) {
      s->explore(c);
      given_up.push_back(c);
    }
  });
  return given_up;
}

}  // namespace vantage
