// The min-latency cover planner (latency.h): seeds, rollouts, local search on the expected time
// itself, and the subset DP that is its oracle on small instances.
#include "vantage/runtime/latency.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "vantage/core/error.h"

namespace vantage {

namespace {
constexpr double kInfCost = std::numeric_limits<double>::infinity();
}

double LatencyProblem::totalMass() const {
  return std::accumulate(atom_mass.begin(), atom_mass.end(), residual_mass);
}

std::string LatencyProblem::check() const {
  const size_t k = start_time.size();
  if (travel.size() != k * k)
    return "travel holds " + std::to_string(travel.size()) +
           " times, not views² = " + std::to_string(k * k);
  if (view_atoms.size() != k)
    return "view_atoms has " + std::to_string(view_atoms.size()) + " views, start_time " +
           std::to_string(k);
  for (const double t : start_time)
    if (!(t >= 0)) return "a start time is negative or NaN";
  for (const double t : travel)
    if (!(t >= 0)) return "a travel time is negative or NaN";
  for (const double m : atom_mass)
    if (!(m >= 0) || !std::isfinite(m)) return "an atom's mass is negative or not finite";
  if (!(residual_mass >= 0) || !std::isfinite(residual_mass))
    return "the residual mass is negative or not finite";
  for (const auto& atoms : view_atoms)
    for (size_t i = 0; i < atoms.size(); ++i)
      if (atoms[i] < 0 || static_cast<size_t>(atoms[i]) >= atom_mass.size() ||
          (i > 0 && atoms[i] <= atoms[i - 1]))
        return "a view's atoms are out of range or not ascending";
  return "";
}

bool LatencyOptions::isValid(std::string* error) const {
  std::string e;
  if (max_evaluations < 0 || max_evaluations > 1'000'000'000)
    e = "max_evaluations must be in 0..1e9";
  else if (max_work < 0 || max_work > 1'000'000'000'000)
    e = "max_work must be in 0..1e12";
  else if (rollouts < 0 || rollouts > 10000)
    e = "rollouts must be in 0..10000";
  else if (!(time_budget_s >= 0 && time_budget_s <= 3600))
    e = "time_budget_s must be in [0, 3600] s";
  if (error) *error = e;
  return e.empty();
}

namespace {

/// What every evaluation and greedy step needs, computed once per instance.
class Instance {
 public:
  explicit Instance(const LatencyProblem& p) : p_(p), atom_views_(p.atom_mass.size()) {
    for (int v = 0; v < p.views(); ++v)
      for (const int32_t a : p.view_atoms[static_cast<size_t>(v)])
        atom_views_[static_cast<size_t>(a)].push_back(v);
    for (const auto& vs : atom_views_) coverable_ += !vs.empty();
    stamp_.assign(p.atom_mass.size(), 0);
    view_stamp_.assign(static_cast<size_t>(p.views()), 0);
  }

  const LatencyProblem& problem() const { return p_; }
  int64_t work() const { return work_; }
  const std::vector<int32_t>& viewsOf(int32_t atom) const {
    return atom_views_[static_cast<size_t>(atom)];
  }

  /// latencyCost, abandoned (+inf) as soon as the sum reaches `bound` (each term is ≥ 0). With
  /// `from` > 0, order[0, from) must be the reference order's (setReference): its sums are reused
  /// and only the rest is walked.
  double cost(const std::vector<int32_t>& order, double bound = kInfCost, size_t from = 0) {
    ++generation_;
    if (from > ref_order_.size() || from > order.size()) from = 0;
    double q = from ? ref_q_[from] : p_.totalMass(), sum = from ? ref_sum_[from] : 0.0;
    int64_t covered = from ? ref_covered_[from] : 0;
    int32_t previous = from ? order[from - 1] : -1;
    const auto before = [&](int32_t position) {
      return position >= 0 && position < static_cast<int32_t>(from);
    };
    for (size_t k = from; k < order.size(); ++k) {
      const int32_t v = order[k];
      if (v < 0 || v >= p_.views() || view_stamp_[static_cast<size_t>(v)] == generation_ ||
          (from && before(ref_position_[static_cast<size_t>(v)])))
        return kInfCost;
      view_stamp_[static_cast<size_t>(v)] = generation_;
      sum += q * (previous < 0 ? p_.start_time[static_cast<size_t>(v)] : p_.time(previous, v));
      if (!(sum < bound)) return kInfCost;
      work_ += 1 + static_cast<int64_t>(p_.view_atoms[static_cast<size_t>(v)].size());
      for (const int32_t a : p_.view_atoms[static_cast<size_t>(v)])
        if (stamp_[static_cast<size_t>(a)] != generation_ &&
            !(from && before(first_seen_[static_cast<size_t>(a)]))) {
          stamp_[static_cast<size_t>(a)] = generation_;
          q -= p_.atom_mass[static_cast<size_t>(a)];
          ++covered;
        }
      previous = v;
    }
    return covered == coverable_ ? sum : kInfCost;
  }

  /// The order whose prefixes cost() may reuse: per position the sum and Q before it, and per
  /// atom and view where it is first seen or taken.
  void setReference(const std::vector<int32_t>& order) {
    ref_order_ = order;
    const size_t n = order.size();
    ref_q_.assign(n + 1, 0);
    ref_sum_.assign(n + 1, 0);
    ref_covered_.assign(n + 1, 0);
    first_seen_.assign(p_.atom_mass.size(), -1);
    ref_position_.assign(static_cast<size_t>(p_.views()), -1);
    double q = p_.totalMass(), sum = 0;
    int64_t covered = 0;
    for (size_t k = 0; k < n; ++k) {
      ref_q_[k] = q;
      ref_sum_[k] = sum;
      ref_covered_[k] = covered;
      const int32_t v = order[k];
      ref_position_[static_cast<size_t>(v)] = static_cast<int32_t>(k);
      sum += q * (k == 0 ? p_.start_time[static_cast<size_t>(v)] : p_.time(order[k - 1], v));
      for (const int32_t a : p_.view_atoms[static_cast<size_t>(v)])
        if (first_seen_[static_cast<size_t>(a)] < 0) {
          first_seen_[static_cast<size_t>(a)] = static_cast<int32_t>(k);
          q -= p_.atom_mass[static_cast<size_t>(a)];
          ++covered;
        }
    }
    ref_q_[n] = q;
    ref_sum_[n] = sum;
    ref_covered_[n] = covered;
  }

 private:
  const LatencyProblem& p_;
  std::vector<std::vector<int32_t>> atom_views_;
  int64_t coverable_ = 0;
  std::vector<uint32_t> stamp_, view_stamp_;
  uint32_t generation_ = 0;
  std::vector<int32_t> ref_order_, first_seen_, ref_position_;
  std::vector<double> ref_q_, ref_sum_;
  std::vector<int64_t> ref_covered_;
  int64_t work_ = 0;  ///< views and atoms walked by cost()
};

/// A sequence built view by view, with each view's unseen atoms (count and mass) kept up to date.
class Builder {
 public:
  explicit Builder(const Instance& in) : in_(in), p_(in.problem()) {
    const int n = p_.views();
    left_.resize(static_cast<size_t>(n));
    gain_.resize(static_cast<size_t>(n));
    used_.assign(static_cast<size_t>(n), 0);
    covered_.assign(p_.atom_mass.size(), 0);
    for (int v = 0; v < n; ++v) {
      left_[static_cast<size_t>(v)] = static_cast<int64_t>(p_.view_atoms[v].size());
      for (const int32_t a : p_.view_atoms[v]) gain_[static_cast<size_t>(v)] += p_.atom_mass[a];
    }
  }
  /// Whether view v would see anything new now.
  bool useful(int32_t v) const { return !used_[v] && left_[v] > 0; }
  /// Takes v (whether or not it adds anything).
  void take(int32_t v) {
    used_[v] = 1;
    order_.push_back(v);
    for (const int32_t a : p_.view_atoms[v]) {
      if (covered_[a]) continue;
      covered_[a] = 1;
      for (const int32_t u : in_.viewsOf(a)) {
        --left_[u];
        gain_[u] -= p_.atom_mass[a];
      }
    }
  }
  double timeTo(int32_t v) const {
    return order_.empty() ? p_.start_time[v] : p_.time(order_.back(), v);
  }
  /// Greedy to the end: the view of most unseen mass per second (Smith's ratio; fewer seconds
  /// first on ties, then the lower index), or the nearest useful view.
  void complete(bool nearest) {
    for (;;) {
      int32_t best = -1;
      double best_score = -kInfCost, best_time = kInfCost;
      for (int32_t v = 0; v < p_.views(); ++v) {
        if (!useful(v)) continue;
        const double t = timeTo(v);
        const double score = nearest ? -t : std::max(gain_[v], 0.0) / std::max(t, 1e-12);
        if (score > best_score || (score == best_score && t < best_time)) {
          best = v;
          best_score = score;
          best_time = t;
        }
      }
      if (best < 0) return;
      take(best);
    }
  }
  /// Takes `order`'s views in turn, skipping those that would add nothing then.
  void follow(const std::vector<int32_t>& order) {
    for (const int32_t v : order)
      if (v >= 0 && v < p_.views() && useful(v)) take(v);
  }
  double gain(int32_t v) const { return gain_[v]; }
  const std::vector<int32_t>& order() const { return order_; }

 private:
  const Instance& in_;
  const LatencyProblem& p_;
  std::vector<int64_t> left_;
  std::vector<double> gain_;
  std::vector<uint8_t> used_, covered_;
  std::vector<int32_t> order_;
};

/// A short open tour from the robot through every view that sees anything: nearest neighbour,
/// then 2-opt on its length (a few passes); views that add nothing in that order are left out.
std::vector<int32_t> tourSeed(const Instance& in) {
  const LatencyProblem& p = in.problem();
  std::vector<int32_t> tour;
  std::vector<uint8_t> in_tour(static_cast<size_t>(p.views()), 0);
  for (int32_t v = 0; v < p.views(); ++v) in_tour[v] = p.view_atoms[v].empty();
  for (;;) {
    int32_t best = -1;
    double best_t = kInfCost;
    for (int32_t v = 0; v < p.views(); ++v) {
      if (in_tour[v]) continue;
      const double t = tour.empty() ? p.start_time[v] : p.time(tour.back(), v);
      if (t < best_t) {
        best_t = t;
        best = v;
      }
    }
    if (best < 0) break;
    in_tour[best] = 1;
    tour.push_back(best);
  }
  // 2-opt on an open path from the robot: reversing tour[i..j] changes two edges.
  const auto at = [&](int i, int j) {  // time from tour[i] (i = −1: the robot) to tour[j]
    return i < 0 ? p.start_time[tour[j]] : p.time(tour[i], tour[j]);
  };
  const int n = static_cast<int>(tour.size());
  for (int pass = 0; pass < 4; ++pass) {
    bool better = false;
    for (int i = 0; i < n - 1; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double before = at(i - 1, i) + (j + 1 < n ? at(j, j + 1) : 0.0);
        const double after = at(i - 1, j) + (j + 1 < n ? at(i, j + 1) : 0.0);
        if (after < before - 1e-9) {
          std::reverse(tour.begin() + i, tour.begin() + j + 1);
          better = true;
        }
      }
    if (!better) break;
  }
  Builder b(in);
  b.follow(tour);
  return b.order();
}

/// First-improvement local search on the cost itself from `order`.
class LocalSearch {
 public:
  LocalSearch(Instance* in, const LatencyOptions& o)
      : in_(*in), p_(in->problem()), o_(o), work_start_(in->work()) {
    start_ = std::chrono::steady_clock::now();
  }
  int64_t work() const { return in_.work() - work_start_; }

  /// Improves *order (cost *cost): descent to a local optimum, then, while budget is left,
  /// iterated local search (a random double bridge or swap of the best order, descent again,
  /// kept when better). @return whether the order returned is a local optimum (its descent
  /// ended because no move improves, not because the budget ran out).
  bool run(std::vector<int32_t>* order, double* cost) {
    std::vector<int32_t> global = *order;
    double global_cost = *cost;
    bool optimum = descend(global, global_cost);
    global = best_;
    global_cost = cost_;
    std::mt19937_64 rng(0x5eed);
    while (!spent() && !global.empty()) {
      std::vector<int32_t> kick = global;
      perturb(&kick, &rng);
      ++evaluations_;
      const double c = in_.cost(kick);
      if (!std::isfinite(c)) continue;
      const bool done = descend(kick, c);
      if (cost_ < global_cost - 1e-12 * std::abs(global_cost)) {
        global = best_;
        global_cost = cost_;
        optimum = done;
      }
    }
    *order = global;
    *cost = global_cost;
    return optimum;
  }
  int64_t evaluations() const { return evaluations_; }

 private:
  /// First-improvement descent from `order` into best_ / cost_; whether it ended at an optimum.
  bool descend(const std::vector<int32_t>& order, double cost) {
    best_ = order;
    cost_ = cost;
    in_.setReference(best_);
    while (!spent())
      if (!(dropMove() || orOptMove() || twoOptMove() || swapMove() || insertMove() ||
            replaceMove()))
        return !spent();
    return false;
  }
  /// A random kick: a double bridge (A B C D → A C B D), an unused view inserted somewhere, or
  /// a view replaced by an unused one (the replaced view moved to the end, so that all is still
  /// seen); descent then drops what no longer helps.
  void perturb(std::vector<int32_t>* order, std::mt19937_64* rng) const {
    const int n = static_cast<int>(order->size());
    std::vector<uint8_t> used(static_cast<size_t>(p_.views()), 0);
    for (const int32_t v : *order) used[v] = 1;
    std::vector<int32_t> unused;
    for (int32_t v = 0; v < p_.views(); ++v)
      if (!used[v] && !p_.view_atoms[v].empty()) unused.push_back(v);
    const int kind = std::uniform_int_distribution<int>(0, unused.empty() ? 0 : 2)(*rng);
    if (kind == 1) {
      const int32_t u = unused[std::uniform_int_distribution<size_t>(0, unused.size() - 1)(*rng)];
      order->insert(order->begin() + std::uniform_int_distribution<int>(0, n)(*rng), u);
      return;
    }
    if (kind == 2) {
      const int32_t u = unused[std::uniform_int_distribution<size_t>(0, unused.size() - 1)(*rng)];
      const int at = std::uniform_int_distribution<int>(0, n - 1)(*rng);
      order->push_back((*order)[at]);
      (*order)[at] = u;
      return;
    }
    if (n >= 4) {
      std::uniform_int_distribution<int> cut(1, n - 1);
      std::array<int, 3> c{cut(*rng), cut(*rng), cut(*rng)};
      std::sort(c.begin(), c.end());
      if (c[0] < c[1] && c[1] < c[2]) {
        std::vector<int32_t> o(order->begin(), order->begin() + c[0]);
        o.insert(o.end(), order->begin() + c[1], order->begin() + c[2]);
        o.insert(o.end(), order->begin() + c[0], order->begin() + c[1]);
        o.insert(o.end(), order->begin() + c[2], order->end());
        *order = o;
        return;
      }
    }
    std::uniform_int_distribution<int> at(0, n - 1);
    std::swap((*order)[at(*rng)], (*order)[at(*rng)]);
  }
  bool spent() {
    if (evaluations_ >= o_.max_evaluations || in_.work() - work_start_ >= o_.max_work) return true;
    if (o_.time_budget_s > 0 && (evaluations_ & 255) == 0)
      timed_out_ =
          timed_out_ ||
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >
              o_.time_budget_s;
    return timed_out_;
  }
  /// Evaluates cand_, which equals best_ before position `from`; keeps it when it is better.
  bool tryCandidate(int from) {
    if (spent()) return false;
    ++evaluations_;
    const double c = in_.cost(cand_, cost_, static_cast<size_t>(from));
    if (c < cost_ - 1e-12 * std::abs(cost_)) {
      best_ = cand_;
      cost_ = c;
      in_.setReference(best_);
      return true;
    }
    return false;
  }
  int n() const { return static_cast<int>(best_.size()); }

  bool dropMove() {
    for (int i = 0; i < n(); ++i) {
      cand_ = best_;
      cand_.erase(cand_.begin() + i);
      if (tryCandidate(i)) return true;
    }
    return false;
  }
  bool orOptMove() {
    for (int len = 1; len <= 3; ++len)
      for (int i = 0; i + len <= n(); ++i) {
        std::vector<int32_t> rest = best_;
        rest.erase(rest.begin() + i, rest.begin() + i + len);
        for (int j = 0; j <= static_cast<int>(rest.size()); ++j) {
          if (j == i) continue;
          cand_ = rest;
          cand_.insert(cand_.begin() + j, best_.begin() + i, best_.begin() + i + len);
          if (tryCandidate(std::min(i, j))) return true;
        }
      }
    return false;
  }
  bool twoOptMove() {
    for (int i = 0; i < n(); ++i)
      for (int j = i + 2; j < n(); ++j) {
        cand_ = best_;
        std::reverse(cand_.begin() + i, cand_.begin() + j + 1);
        if (tryCandidate(i)) return true;
      }
    return false;
  }
  bool swapMove() {
    for (int i = 0; i < n(); ++i)
      for (int j = i + 2; j < n(); ++j) {
        cand_ = best_;
        std::swap(cand_[i], cand_[j]);
        if (tryCandidate(i)) return true;
      }
    return false;
  }
  std::vector<int32_t> unused() const {
    std::vector<uint8_t> used(static_cast<size_t>(p_.views()), 0);
    for (const int32_t v : best_) used[v] = 1;
    std::vector<int32_t> u;
    for (int32_t v = 0; v < p_.views(); ++v)
      if (!used[v] && !p_.view_atoms[v].empty()) u.push_back(v);
    return u;
  }
  bool insertMove() {
    for (const int32_t u : unused())
      for (int j = 0; j <= n(); ++j) {
        cand_ = best_;
        cand_.insert(cand_.begin() + j, u);
        if (tryCandidate(j)) return true;
      }
    return false;
  }
  bool replaceMove() {
    for (const int32_t u : unused())
      for (int i = 0; i < n(); ++i) {
        cand_ = best_;
        cand_[i] = u;
        if (tryCandidate(i)) return true;
      }
    return false;
  }

  Instance& in_;
  const LatencyProblem& p_;
  const LatencyOptions& o_;
  std::vector<int32_t> best_, cand_;
  double cost_ = kInfCost;
  int64_t evaluations_ = 0;
  bool timed_out_ = false;
  int64_t work_start_ = 0;
  std::chrono::steady_clock::time_point start_;
};

void checkProblem(const LatencyProblem& p) {
  const std::string why = p.check();
  if (!why.empty()) throw Error("expected-time instance: " + why);
}

}  // namespace

double latencyCost(const LatencyProblem& p, const std::vector<int32_t>& order) {
  checkProblem(p);
  Instance in(p);
  return in.cost(order);
}

LatencyPlan planLatency(const LatencyProblem& p, const LatencyOptions& o,
                        const std::vector<int32_t>& previous) {
  checkProblem(p);
  std::string why;
  if (!o.isValid(&why)) throw Error("expected-time planner: " + why);
  Instance in(p);
  LatencyPlan plan;
  const auto seed = [&](const std::string& name, std::vector<int32_t> order) {
    const double c = in.cost(order);
    plan.seeds.push_back({name, std::move(order), c});
  };
  {
    Builder b(in);
    b.complete(false);
    seed("greedy_rate", b.order());
  }
  {
    Builder b(in);
    b.complete(true);
    seed("nearest", b.order());
  }
  seed("tour", tourSeed(in));
  if (!previous.empty()) {
    Builder b(in);
    b.follow(previous);
    b.complete(false);
    seed("previous", b.order());
  }
  // Rollouts: the first views of most gain per second, each completed greedily.
  {
    const Builder fresh(in);
    std::vector<std::pair<double, int32_t>> first;
    for (int32_t v = 0; v < p.views(); ++v)
      if (fresh.useful(v)) first.push_back({-fresh.gain(v) / std::max(p.start_time[v], 1e-12), v});
    std::sort(first.begin(), first.end());
    for (size_t r = 0; r < first.size() && static_cast<int>(r) < o.rollouts; ++r) {
      Builder b(in);
      b.take(first[r].second);
      b.complete(false);
      seed("rollout", b.order());
    }
  }
  // The best seed (the first of equals), then local search from it.
  const LatencySeed* best = &plan.seeds.front();
  for (const LatencySeed& s : plan.seeds)
    if (s.cost < best->cost) best = &s;
  plan.order = best->order;
  plan.cost = best->cost;
  if (std::isfinite(plan.cost)) {
    LocalSearch ls(&in, o);
    plan.local_optimum = ls.run(&plan.order, &plan.cost);
    plan.evaluations = ls.evaluations();
    plan.work = ls.work();
  }
  return plan;
}

LatencyPlan exactLatency(const LatencyProblem& p) {
  checkProblem(p);
  const int k = p.views();
  if (k > kMaxExactViews)
    throw Error("expected-time instance: " + std::to_string(k) + " views; the exact solver takes " +
                std::to_string(kMaxExactViews) + " at most");
  LatencyPlan plan;
  // Each atom as the set of views that see it; Q of every subset of views.
  std::vector<uint32_t> atom_set(p.atom_mass.size(), 0);
  for (int v = 0; v < k; ++v)
    for (const int32_t a : p.view_atoms[v]) atom_set[a] |= 1u << v;
  const uint32_t subsets = 1u << k;
  std::vector<double> q(subsets, p.totalMass());
  std::vector<uint8_t> complete(subsets, 1);
  for (uint32_t s = 0; s < subsets; ++s)
    for (size_t a = 0; a < atom_set.size(); ++a) {
      if (atom_set[a] & s)
        q[s] -= p.atom_mass[a];
      else if (atom_set[a])
        complete[s] = 0;
    }
  if (complete[0]) {  // nothing any view sees: nothing to do
    plan.cost = 0;
    plan.local_optimum = true;
    return plan;
  }
  // f[s·k + j]: the least cost of taking exactly the views of s, ending at j ∈ s.
  std::vector<double> f(static_cast<size_t>(subsets) * k, kInfCost);
  std::vector<int8_t> from(static_cast<size_t>(subsets) * k, -1);
  for (int j = 0; j < k; ++j) f[(size_t{1} << j) * k + j] = q[0] * p.start_time[j];
  double best = kInfCost;
  size_t best_state = 0;
  for (uint32_t s = 1; s < subsets; ++s)
    for (int j = 0; j < k; ++j) {
      const double here = f[static_cast<size_t>(s) * k + j];
      if (!std::isfinite(here)) continue;
      if (complete[s]) {
        if (here < best) {
          best = here;
          best_state = static_cast<size_t>(s) * k + j;
        }
        continue;  // another view only adds time
      }
      for (int n = 0; n < k; ++n) {
        if (s & (1u << n)) continue;
        const size_t to = static_cast<size_t>(s | (1u << n)) * k + n;
        const double c = here + q[s] * p.time(j, n);
        if (c < f[to]) {
          f[to] = c;
          from[to] = static_cast<int8_t>(j);
        }
      }
    }
  if (!std::isfinite(best)) return plan;
  for (size_t st = best_state;;) {
    const auto s = static_cast<uint32_t>(st / k);
    const int j = static_cast<int>(st % k);
    plan.order.push_back(j);
    if (from[st] < 0) break;
    st = static_cast<size_t>(s & ~(1u << j)) * k + from[st];
  }
  std::reverse(plan.order.begin(), plan.order.end());
  plan.cost = best;
  plan.local_optimum = true;
  return plan;
}

}  // namespace vantage
