#pragma once
/// @file expected_time.h
/// Policy::kExpectedTime (issue 31): plan a sequence of views for the least expected time to find
/// under a prior, take its first view, plan again on arrival. Per bundle and prior, once: a
/// reduced set of key views (orientations whose cells another orientation of the same position
/// sees pruned; a greedy weighted set cover of the prior mass and randomised covers, merged) and
/// their travel-time table. At each decision: the key views' unseen mass from the search state,
/// grouped into atoms, with today's greedy choice (viewpoint_time's) among them when it is not a
/// key view, and latency.h's planner over them.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vantage/runtime/latency.h"
#include "vantage/runtime/search.h"

namespace vantage {

struct KeyViewOptions {
  int randomized_covers = 3;   ///< covers besides the greedy one, gains scaled by U(1 − r, 1)
  double randomization = 0.3;  ///< r
  /// A view is not a key view when it would add fewer new cells than this to its cover (the
  /// rest of the area is left to the completion: viewpoint_time where no key view adds any).
  int min_new_cells = 3;
  /// Besides the covers, the view of most prior mass in each spacing_m × spacing_m block of the
  /// viewpoint grid: cheap views near wherever the robot is, which covers (all area, no travel)
  /// leave out. 0: none.
  double spacing_m = 0.5;
  int max_views = 400;  ///< key views at most (the travel table is max_views²)
  uint64_t seed = 1;
  bool isValid(std::string* error) const;
};

struct ExpectedTimeOptions {
  KeyViewOptions keys;
  LatencyOptions search;
  /// @param[out] error naming the field (keys.…, search.…). @return whether valid.
  bool isValid(std::string* error) const;
};

/// The offline part: the key views and the time between each two of them.
struct KeyViews {
  std::vector<int64_t> views;    ///< bundle viewpoints, ascending
  std::vector<double> travel_s;  ///< views² row-major: drive + turn/tilt + dwell; +inf: no path
  int64_t dominated = 0;         ///< orientations pruned: another of their position sees more
  int covers = 0;                ///< set covers merged
  int64_t spread = 0;            ///< key views from the spacing_m blocks (not in a cover)
  /// Share of the prior mass that some viewpoint sees which some key view sees.
  double covered_share = 0;
  double seconds = 0;  ///< to select them and fill the table
  double time(size_t j, size_t k) const { return travel_s[j * views.size() + k]; }
};

/// @throws Error when the prior does not fit the bundle (checkPrior) or the options are invalid.
KeyViews selectKeyViews(const Bundle& b, const std::vector<double>& prior, const RobotOptions& r,
                        const KeyViewOptions& o = {});

/// One decision of the expected_time policy.
struct ExpectedTimePlan {
  Decision decision;              ///< the first view of the plan (score: expected_time_s)
  std::vector<int64_t> sequence;  ///< the planned views (bundle viewpoints), first to last
  /// The plan's modelled expected time to find from now, seconds, over the prior mass still unseen
  /// that a reachable viewpoint sees (NaN when the decision fell back).
  double expected_time_s = std::numeric_limits<double>::quiet_NaN();
  double unseen_mass = 0;     ///< prior mass not yet explored (of 1)
  double reachable_mass = 0;  ///< of it, what a reachable, allowed viewpoint sees
  /// No key view sees unexplored mass: the decision is viewpoint_time's (the rest of the area).
  bool fallback = false;
  LatencyPlan search;  ///< the planner's result over the key views (seeds, evaluations)
};

/// Key views for a bundle and a prior (built once), and a decision from any search state.
class ExpectedTimePlanner {
 public:
  /// @throws Error as selectKeyViews, or when the options are not valid.
  ExpectedTimePlanner(const Bundle& b, std::vector<double> prior, const RobotOptions& r,
                      ExpectedTimeOptions o = {});
  const KeyViews& keyViews() const { return keys_; }
  const std::vector<double>& prior() const { return prior_; }

  /// The instance at this state: the allowed, reachable key views that see unexplored mass and
  /// their atoms (`views` gets their bundle viewpoints), and `extra` (a viewpoint that is not a
  /// key view, with its travel times extra_tt) last when it sees unexplored mass.
  LatencyProblem problem(const SearchState& s, const TravelTimes& tt, const Pose2& robot,
                         const DecideOptions& d, std::vector<int64_t>* views,
                         double* reachable_mass, int64_t extra = -1,
                         const TravelTimes* extra_tt = nullptr) const;
  /// The decision from `robot` (tt: its full travel times). `previous`: the last plan's
  /// sequence, which seeds this one.
  ExpectedTimePlan plan(const SearchState& s, const TravelTimes& tt, const Pose2& robot,
                        const DecideOptions& d, const std::vector<int64_t>& previous = {}) const;

 private:
  const Bundle* b_;
  std::vector<double> prior_;
  RobotOptions r_;
  ExpectedTimeOptions o_;
  KeyViews keys_;
  std::vector<int32_t> key_of_;  ///< bundle viewpoint → key view index, or −1
  /// Per cell: how many viewpoints at reachable positions inside the region see it (the
  /// blacklist is taken off at each decision, from its views' rows); kept while the reachable
  /// positions stay the same (their hash `reach_key_`), made again from those positions' rows
  /// of V otherwise (all of V, 0.15 G entries, on the tiled 60 × 64 m world were it one room).
  mutable std::vector<int32_t> reach_count_;
  mutable uint64_t reach_key_ = 0;
};

}  // namespace vantage
