// embree: target-centric. One occlusion ray per (position, cell) pair in some frustum, shared by
// every orientation, cast in Embree packets against the map's exposed voxel faces.
#include <chrono>
#include <cmath>

#include "backends.h"
#include "vantage/core/error.h"
#include "vantage/precompute/ray_scene.h"

namespace vantage::visibility {

CsrPattern embreeTargetCentric(const Job& job, VisibilityStats* stats) {
  double setup_s = 0;
  Counters counters;
  // Only the faces the segments can meet. No scene (null) answers every segment clear: there
  // are no faces where segments run, or no segments (no positions or no cells).
  const std::vector<VoxelBox> regions = segmentRegions(job);
  const std::unique_ptr<RayScene> scene =
      regions.empty() ? nullptr : faceScene(job, &setup_s, &counters.faces, regions);
  // Per thread: the packets' inputs (thread_local: the occluder runs inside targetCentric's
  // per-thread loop).
  struct Packet {
    std::vector<float> org, dir, tfar;
  };
  tbb::enumerable_thread_specific<Packet> packets;
  Rows rows = targetCentric(
      job, &counters, [&](const double c[3], const Candidates& cand, uint8_t* blocked) {
        Packet& pk = packets.local();
        const auto n = static_cast<int>(cand.cell.size());
        pk.org.resize(3 * n);
        pk.dir.resize(3 * n);
        pk.tfar.resize(n);
        for (int q = 0; q < n; ++q) {
          const auto& r = cand.ray[q];
          for (int a = 0; a < 3; ++a) {
            pk.org[3 * q + a] = static_cast<float>(c[a]);
            pk.dir[3 * q + a] = static_cast<float>(r.v[a] / r.distance_m);
          }
          pk.tfar[q] = static_cast<float>(r.distance_m - job.test.target_epsilon_m);
        }
        if (scene) scene->occluded(pk.org.data(), pk.dir.data(), pk.tfar.data(), n, blocked);
      });
  counters.fill(stats, setup_s);
  return assemble(rows, static_cast<int64_t>(job.targets.points.size()));
}

}  // namespace vantage::visibility
