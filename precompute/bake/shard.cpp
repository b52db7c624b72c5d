// Sharing a bake's positions out to ranks and merging their rows (shard.h).
#include "vantage/precompute/shard.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "vantage/core/error.h"
#include "vantage/kernels/visibility.h"

namespace vantage {

std::vector<int64_t> ShardPlan::positions(int rank) const {
  std::vector<int64_t> out;
  for (int c = rank; c < chunks(); c += ranks)
    for (int64_t p = bounds[static_cast<size_t>(c)]; p < bounds[static_cast<size_t>(c) + 1]; ++p)
      out.push_back(p);
  return out;
}

ShardPlan planShards(const Viewpoints& vps, const Targets& targets, double reach_m, int ranks,
                     int chunks_per_rank) {
  if (ranks < 1 || chunks_per_rank < 1) throw Error("a bake needs at least one rank and chunk");
  const auto n = static_cast<int64_t>(vps.positions.size());
  // The cost of a position: 1, plus the container cells within reach in xy (the pairs the bake
  // tests; the boxes skip whole containers out of reach).
  const std::vector<kernels::TargetBox> boxes = targetBoxes(targets);
  const double reach2 = reach_m * reach_m;
  std::vector<double> cost(static_cast<size_t>(n), 1.0);
  for (int64_t p = 0; p < n; ++p) {
    const auto& xy = vps.positions[static_cast<size_t>(p)];
    for (const auto& b : boxes) {
      if (kernels::boxDistance2(b, xy[0], xy[1]) > reach2) continue;
      for (int64_t t = b.first; t < b.first + b.count; ++t) {
        const auto& tp = targets.points[static_cast<size_t>(t)];
        const double dx = tp[0] - xy[0], dy = tp[1] - xy[1];
        if (dx * dx + dy * dy <= reach2) cost[static_cast<size_t>(p)] += 1.0;
      }
    }
  }
  ShardPlan plan;
  plan.ranks = ranks;
  plan.orientations = vps.orientations();
  const int64_t chunks =
      std::max<int64_t>(1, std::min<int64_t>(static_cast<int64_t>(ranks) * chunks_per_rank, n));
  const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
  plan.bounds.assign(static_cast<size_t>(chunks) + 1, n);
  plan.bounds[0] = 0;
  double sum = 0;
  int64_t p = 0;
  for (int64_t c = 1; c < chunks; ++c) {
    const double goal = total * static_cast<double>(c) / static_cast<double>(chunks);
    while (p < n && sum + cost[static_cast<size_t>(p)] / 2 < goal)
      sum += cost[static_cast<size_t>(p++)];
    plan.bounds[static_cast<size_t>(c)] = p;
  }
  return plan;
}

ShardRows shardRows(const CsrPattern& v, const ShardPlan& plan, int rank) {
  const int64_t k = plan.orientations;
  ShardRows s;
  for (int c = rank; c < plan.chunks(); c += plan.ranks) {
    const int64_t first = plan.bounds[static_cast<size_t>(c)] * k;
    const int64_t last = plan.bounds[static_cast<size_t>(c) + 1] * k;
    if (last > v.rows) throw Error("a shard's rows lie past V's " + std::to_string(v.rows));
    const int64_t base = static_cast<int64_t>(s.indices.size());
    for (int64_t r = first; r < last; ++r)
      s.indptr.push_back(base + v.indptr[static_cast<size_t>(r) + 1] -
                         v.indptr[static_cast<size_t>(first)]);
    s.indices.insert(s.indices.end(), v.indices.begin() + v.indptr[static_cast<size_t>(first)],
                     v.indices.begin() + v.indptr[static_cast<size_t>(last)]);
  }
  return s;
}

CsrPattern mergeShards(const std::vector<ShardRows>& parts, const ShardPlan& plan, int64_t rows,
                       int64_t cols) {
  if (static_cast<int>(parts.size()) != plan.ranks)
    throw Error("merging a sharded bake: " + std::to_string(parts.size()) + " parts for " +
                std::to_string(plan.ranks) + " ranks");
  const int64_t k = plan.orientations;
  if (plan.bounds.empty() || plan.bounds.back() * k != rows)
    throw Error("merging a sharded bake: the plan's positions are not V's rows");
  for (size_t r = 0; r < parts.size(); ++r) {
    const ShardRows& part = parts[r];
    int64_t expected = 0;
    for (int c = static_cast<int>(r); c < plan.chunks(); c += plan.ranks)
      expected +=
          (plan.bounds[static_cast<size_t>(c) + 1] - plan.bounds[static_cast<size_t>(c)]) * k;
    const std::string who = "merging a sharded bake: rank " + std::to_string(r) + "'s rows ";
    if (part.rowCount() != expected)
      throw Error(who + "are " + std::to_string(part.rowCount()) + ", its positions have " +
                  std::to_string(expected) + " (were the ranks given the same inputs?)");
    if (part.indptr.front() != 0 || part.indptr.back() != static_cast<int64_t>(part.indices.size()))
      throw Error(who + "are corrupt (row pointers do not match the entries)");
    for (size_t i = 1; i < part.indptr.size(); ++i)
      if (part.indptr[i] < part.indptr[i - 1])
        throw Error(who + "are corrupt (row pointers decrease)");
    for (const int32_t c : part.indices)
      if (c < 0 || c >= cols)
        throw Error(who + "name a cell outside the " + std::to_string(cols) + " targets");
  }
  CsrPattern v;
  v.rows = rows;
  v.cols = cols;
  v.indptr.assign(static_cast<size_t>(rows) + 1, 0);
  int64_t nnz = 0;
  for (const auto& part : parts) nnz += static_cast<int64_t>(part.indices.size());
  v.indices.reserve(static_cast<size_t>(nnz));
  std::vector<int64_t> cursor(parts.size(), 0);  // each part's next row
  for (int c = 0; c < plan.chunks(); ++c) {
    const ShardRows& part = parts[static_cast<size_t>(plan.owner(c))];
    int64_t& at = cursor[static_cast<size_t>(plan.owner(c))];
    const int64_t first = plan.bounds[static_cast<size_t>(c)] * k;
    const int64_t count = plan.bounds[static_cast<size_t>(c) + 1] * k - first;
    const int64_t from = part.indptr[static_cast<size_t>(at)];
    const int64_t to = part.indptr[static_cast<size_t>(at + count)];
    const int64_t base = static_cast<int64_t>(v.indices.size()) - from;
    for (int64_t i = 0; i < count; ++i)
      v.indptr[static_cast<size_t>(first + i) + 1] =
          base + part.indptr[static_cast<size_t>(at + i) + 1];
    v.indices.insert(v.indices.end(), part.indices.begin() + from, part.indices.begin() + to);
    at += count;
  }
  return v;
}

}  // namespace vantage
