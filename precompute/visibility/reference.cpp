// reference: target-centric with OctoMap's own castRay on the map's OcTree. Plain and slow: the
// oracle the other backends are tested against, and the benchmark's baseline.
#include <octomap/OcTree.h>

#include <chrono>

#include "backends.h"

namespace vantage::visibility {

CsrPattern referenceCastRay(const Job& job, VisibilityStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<octomap::OcTree> tree = job.map.toOcTree();
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool ignore_unknown = !job.options.unknown_occludes;
  Counters counters;
  Rows rows = targetCentric(
      job, &counters, [&](const double c[3], const Candidates& cand, uint8_t* blocked) {
        const octomap::point3d origin(static_cast<float>(c[0]), static_cast<float>(c[1]),
                                      static_cast<float>(c[2]));
        for (size_t q = 0; q < cand.cell.size(); ++q) {
          const auto& tp = job.targets.points[cand.cell[q]];
          const octomap::point3d v(tp[0] - origin.x(), tp[1] - origin.y(), tp[2] - origin.z());
          const double range = v.norm() - job.test.target_epsilon_m;
          octomap::point3d end;
          const bool hit = tree->castRay(origin, v, end, ignore_unknown, range);
          // castRay's false means "max range reached" or "unknown reached": tell them apart.
          blocked[q] = hit || (end - origin).norm() <= range;
        }
      });
  counters.fill(stats, setup_s);
  return assemble(rows, static_cast<int64_t>(job.targets.points.size()));
}

}  // namespace vantage::visibility
