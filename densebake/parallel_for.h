#pragma once
// densebake's one parallel loop (private to densebake): TBB in the project's build, a plain
// thread pool in the standalone GPU check (bench/gpu_check builds these sources without TBB).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#ifdef VANTAGE_DENSEBAKE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace vantage::densebake::detail {

/// Runs body(begin, end) over [0, n) in chunks of about `grain`, on `threads` threads (0: all):
/// TBB in the project's build, a plain thread pool in the standalone GPU check (no TBB there).
template <typename Body>
void parallelFor(int64_t n, int threads, int64_t grain, Body&& body) {
  if (n <= 0) return;
#ifdef VANTAGE_DENSEBAKE_TBB
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, grain),
                      [&](const tbb::blocked_range<int64_t>& r) { body(r.begin(), r.end()); });
  };
  if (threads > 0)
    tbb::task_arena(threads).execute(run);
  else
    run();
#else
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<int64_t>(threads, (n + grain - 1) / grain));
  std::atomic<int64_t> next{0};
  auto worker = [&] {
    for (int64_t b; (b = next.fetch_add(grain)) < n;) body(b, std::min(n, b + grain));
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
#endif
}

}  // namespace vantage::densebake::detail
