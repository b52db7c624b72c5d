#pragma once
/// @file search.h
/// Next best view (paper §4.2): the search state over container cells, travel times from the
/// robot, and the policies: the paper's method and the baselines it is compared with (§6).
/// Depends on the bundle only (no Embree, OctoMap or CUDA).

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/runtime/bundle.h"

namespace vantage {

struct RobotOptions {
  double v_lin_mps = 0.3;    ///< forward speed
  double omega_radps = 0.6;  ///< turning speed
  double t_dwell_s = 1.0;    ///< time to take one view (keeps 1/t finite at the robot's cell)
  /// How fast a pan/tilt unit (or a head) tilts the camera between the bake's tilt settings;
  /// it tilts while the base turns (bundles with one tilt never need it).
  double tilt_radps = 1.0;
  bool isValid(std::string* error) const;
};

/// Shortest paths over the viewpoint grid (8-neighbour Dijkstra with exact diagonal costs) from
/// the robot's cell; unreachable cells have distance +inf.
struct TravelTimes {
  int32_t start_cell = -1;
  std::vector<double> distance_m;  ///< per grid cell
  std::vector<int32_t> previous;   ///< per grid cell, -1 at the start or unreachable
  /// Cells from the start to `cell` (empty when unreachable).
  std::vector<int32_t> path(int32_t cell) const;
};
/// @throws Error when the pose is off the grid or not on a navigable cell (one line, with the
///         nearest navigable cell as a hint).
TravelTimes travelTimes(const Bundle& b, const Pose2& robot);

/// Time to reach viewpoint (position p, orientation o) and take the view:
/// path / v_lin + max(|yaw change| / ω, |tilt change| / ω_tilt) + t_dwell, the camera tilting
/// from `camera_tilt_rad` (its tilt now, relative to the mount's pitch) while the base turns.
double viewpointTime(const Bundle& b, const TravelTimes& tt, const Pose2& robot, int64_t viewpoint,
                     const RobotOptions& r, double camera_tilt_rad = 0.0);

/// What has been seen: an explored flag per container cell; NewA (cells) per viewpoint, kept up to
/// date incrementally through Vᵀ.
class SearchState {
 public:
  explicit SearchState(const Bundle& b);
  /// Marks a cell explored: decrements NewA of exactly the viewpoints in its row of Vᵀ.
  /// @return whether it was new.
  bool explore(int64_t cell);
  /// Explores every cell viewpoint v sees (the ideal sensor); returns how many were new.
  int64_t observe(int64_t viewpoint);
  /// NewA recomputed from scratch as V · unexplored with CHOLMOD (for tests and checks).
  std::vector<int32_t> recomputeNewArea() const;
  int32_t newArea(int64_t viewpoint) const { return new_area_[static_cast<size_t>(viewpoint)]; }
  bool explored(int64_t cell) const { return explored_[static_cast<size_t>(cell)] != 0; }
  int64_t exploredCount() const { return explored_count_; }
  double prevAreaM2() const { return explored_count_ * b_->cellArea(); }
  double totalAreaM2() const { return b_->cells() * b_->cellArea(); }
  const std::vector<uint8_t>& exploredMask() const { return explored_; }
  /// @throws Error when the mask's size is not the bundle's cell count.
  void setExploredMask(const std::vector<uint8_t>& mask);

 private:
  const Bundle* b_;
  PackedRows v_, vt_;  ///< the bundle's V and Vᵀ
  std::vector<uint8_t> explored_;
  std::vector<int32_t> new_area_;
  int64_t explored_count_ = 0;
};

/// A real sensor may not deliver what V promised (a grazing angle, noise, something in the way).
/// After a view of `viewpoint`, each cell of its row of V still unexplored gets one more miss in
/// `misses` (one count per container cell, sized on first use); a cell with `give_up_after`
/// misses is marked explored, so NewA stops counting it, as a robot stops chasing a cell it
/// cannot make out. The simulator and the ROS node do this after every view.
/// @return the cells given up by this view.
std::vector<int32_t> giveUpMissed(const Bundle& b, SearchState* s, int64_t viewpoint,
                                  std::vector<uint8_t>* misses, int give_up_after = 3);

/// How decide() picks the next viewpoint.
enum class Policy {
  kViewpointTime,  ///< argmax NewA / (TotalA − PrevA) / t: the paper's eq. 1 over time
  kViewpointOnly,  ///< argmax NewA, travel ignored
  /// Nearest frontier view: the quickest view that sees any frontier cell (Yamauchi's nearest
  /// frontier, adapted to container borders; each view tends to add a thin strip).
  kFrontier,
  /// explore_lite (hrnr/m-explore): frontier cells clustered, the cluster of least
  /// FrontierOptions cost chosen, and the view that sees most of it. Where no view sees a
  /// frontier cell but some see unexplored cells, those cells are clustered instead, so that the
  /// search ends, as the others do, only when no reachable view adds area.
  kFrontierClusters,
  /// The least expected time to find under a prior (issue 31): a sequence over key views planned
  /// on E[T] = Σ Q_{k−1}·τ_k, its first view taken, planned again on arrival (expected_time.h).
  /// It keeps key views and the last plan between decisions, so only a SearchSession plans with
  /// it; decide() refuses it.
  kExpectedTime,
};
/// "viewpoint_time", "viewpoint_only", "frontier", "frontier_clusters", "expected_time".
/// @throws Error for anything else, listing the names.
Policy parsePolicy(const std::string& name);
/// The name parsePolicy() reads.
const char* policyName(Policy p);

/// Why a decision has no view (Decision::why_none); noneReasonText() says it in words.
enum class NoneReason {
  kNone,                  ///< there is a view
  kAllExplored,           ///< every container cell is explored
  kNoViewpointReachable,  ///< every reachable viewpoint is outside the region or blacklisted
  kNoNewArea,             ///< no reachable viewpoint sees unexplored container area
  kNoFrontier,            ///< no reachable viewpoint sees a frontier of unexplored area
};
/// The reason as `vantage plan` prints it ("reason"), e.g. "all container area has been explored".
const char* noneReasonText(NoneReason r);

struct Decision {
  int64_t viewpoint = -1;  ///< -1: nothing reachable adds area (why_none says why)
  double score = 0;        ///< the policy's score (viewpoint_time: NewA/(TotalA−PrevA)/t)
  double new_area_m2 = 0, time_s = 0, path_m = 0;
  NoneReason why_none = NoneReason::kNone;  ///< when viewpoint == -1
};

/// explore_lite's frontier weighting (its explore.launch defaults), for
/// Policy::kFrontierClusters: cost = potential_scale · distance_m − gain_scale · size_m, where
/// distance_m is the robot's path to the nearest position with a view of the cluster and size_m
/// is the cluster's cell count · map resolution (explore_lite's frontier length).
struct FrontierOptions {
  double potential_scale = 3.0;      ///< cost per metre of travel
  double gain_scale = 1.0;           ///< gain per metre of frontier
  double min_frontier_size_m = 0.5;  ///< shorter clusters wait until no longer one is left
  /// @param[out] error why not, when given; empty when valid.
  /// @return whether both scales are finite and ≥ 0 and the minimum size is finite and ≥ 0.
  bool isValid(std::string* error) const;
};

struct DecideOptions {
  double camera_tilt_rad = 0.0;               ///< the camera's tilt now (bundles with tilts)
  std::vector<int64_t> blacklist;             ///< viewpoints never to choose (failed goals)
  std::vector<std::array<double, 2>> region;  ///< when ≥ 3 points: only viewpoints inside
  FrontierOptions frontier;                   ///< for Policy::kFrontierClusters
};

/// Frontier cells (unexplored container cells with a 4-neighbour on the map grid that is
/// explored, not a container cell or of another container) grouped into clusters by
/// 8-connectivity on the map grid, within one container (the 4th value of a target row), as
/// explore_lite's buildNewFrontier groups frontier cells.
/// @return per cluster its cell indices, ascending; clusters ordered by their first cell.
std::vector<std::vector<int32_t>> frontierClusters(const Bundle& b, const SearchState& s);

/// The next viewpoint under a policy. Unreachable and blacklisted viewpoints are never returned.
/// @throws Error when the policy is kFrontierClusters and d.frontier is not valid, or
///         kExpectedTime (a SearchSession's policy).
Decision decide(const Bundle& b, const SearchState& s, const TravelTimes& tt, const Pose2& robot,
                Policy policy, const RobotOptions& r, const DecideOptions& d = {});

/// Policy::kViewpointTime's decision with the travel times computed nearest first, scoring each
/// position as its distance becomes final, and stopped once no position farther away can score
/// better (its time is at least its path's, its NewA at most the largest left): the decision of
/// travelTimes + decide, exactly, from part of the grid when a good view is near.
/// @param[out] tt the travel times of the cells settled before the stop (the others +inf): the
///                decision's path and those nearer than it.
/// @throws Error as travelTimes for a pose off the grid or not navigable.
Decision decideNearestFirst(const Bundle& b, const SearchState& s, const Pose2& robot,
                            const RobotOptions& r, const DecideOptions& d, TravelTimes* tt);

}  // namespace vantage
