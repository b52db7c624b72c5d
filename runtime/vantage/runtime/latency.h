#pragma once
/// @file latency.h
/// The expected time to find (issue 31). With one static object and a prior mass on the container
/// cells, a sequence of views v1…vL from the robot has E[T]·Q0 = Σ_k Q_{k−1}·τ(v_{k−1}, v_k), Q_k
/// the mass still unseen after k views: a min-latency cover problem (a deliveryman problem whose
/// "customers" are sets of cells), NP-hard. This header holds the problem in the abstract (views,
/// their times, the atoms of mass each one sees), the planner over it and its exact oracle, so
/// that both are tested on random instances as on bundles; expected_time.h builds the instance
/// from a bundle and a search.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace vantage {

/// One instance: a robot, views it can take (each with its time from the robot and from each
/// other view, taking the view included) and atoms of prior mass (cells seen by the same views).
struct LatencyProblem {
  std::vector<double> start_time;                ///< per view: τ(robot, k), drive + turn + dwell
  std::vector<double> travel;                    ///< views × views, row-major: τ(j, k)
  std::vector<double> atom_mass;                 ///< per atom, > 0
  std::vector<std::vector<int32_t>> view_atoms;  ///< per view the atoms it sees, ascending
  /// Mass no view of the instance sees: unseen at the end of any sequence, so it weighs every
  /// second of it.
  double residual_mass = 0;

  int views() const { return static_cast<int>(start_time.size()); }
  double time(int j, int k) const {
    return travel[static_cast<size_t>(j) * start_time.size() + static_cast<size_t>(k)];
  }
  double totalMass() const;
  /// @return "" when consistent, else what is wrong (sizes, an atom out of range, a negative or
  ///         non-finite mass or time).
  std::string check() const;
};

/// Σ_k Q_{k−1}·τ_k in mass·seconds (divide by totalMass() for seconds): +inf when the order
/// repeats a view, names one out of range, or leaves an atom some view sees unseen (every plan
/// covers all it can).
double latencyCost(const LatencyProblem& p, const std::vector<int32_t>& order);

struct LatencyOptions {
  /// Sequences evaluated by the local search at most (deterministic: the same plan on any
  /// machine). The seeds and rollouts are not counted.
  int64_t max_evaluations = 60000;
  /// Work of the local search at most, in views and atoms walked (deterministic as
  /// max_evaluations, and proportional to time: long plans over many atoms get fewer moves).
  int64_t max_work = 2'000'000;
  int rollouts = 6;  ///< first views tried with a greedy completion (the best by gain per second)
  /// Wall-clock cap on the local search, seconds; 0: none (only max_evaluations bounds it). A cap
  /// makes plans depend on the machine's speed.
  double time_budget_s = 0;
  /// @param[out] error why not, when given. @return whether the bounds are sane.
  bool isValid(std::string* error) const;
};

/// A starting order and its cost, as the planner saw it.
struct LatencySeed {
  std::string name;  ///< greedy_rate, nearest, tour, previous, rollout
  std::vector<int32_t> order;
  double cost = std::numeric_limits<double>::infinity();
};

struct LatencyPlan {
  std::vector<int32_t> order;  ///< views to take, first to last (empty: nothing left to see)
  double cost = std::numeric_limits<double>::infinity();  ///< latencyCost(order)
  std::vector<LatencySeed> seeds;                         ///< every seed, before local search
  int64_t evaluations = 0, work = 0;
  bool local_optimum = false;  ///< no or-opt, 2-opt, swap, insert, replace or drop move improves
};

/// The planner: seeds (the greedy gain-per-second rule, nearest first, a short tour through the
/// views, the rest of `previous`, and rollouts: one first view each then greedy), the best of
/// them improved by local search on latencyCost itself (or-opt, 2-opt, swap, insert, replace,
/// drop; first improvement) until no move improves or the budget is spent. Never worse than any
/// seed. `previous` may name views of the instance in any state: repeats and views out of range
/// are dropped.
LatencyPlan planLatency(const LatencyProblem& p, const LatencyOptions& o = {},
                        const std::vector<int32_t>& previous = {});

/// The largest instance exactLatency() solves.
inline constexpr int kMaxExactViews = 16;
/// The optimum by dynamic programming over subsets (Q after a set of views does not depend on
/// their order): O(2^K·K²). @throws Error when the instance has more than kMaxExactViews views.
LatencyPlan exactLatency(const LatencyProblem& p);

}  // namespace vantage
