// Replaying a recorded depth sequence (replay.h).
#include "vantage/perception/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

std::string ReplayOptions::problem() const {
  if (!(units_per_m > 0 && units_per_m < 1e7))
    return "units_per_m must be the images' units per metre (TUM: 5000)";
  if (!(max_dt_s > 0 && max_dt_s <= 1))
    return "max_dt_s must be in (0, 1] s: how far a pose may lie from its frame in time";
  if (every < 1) return "every must be a whole number >= 1";
  if (!find.empty() && !store) return "find needs a model store (models)";
  return "";
}

ReplayResult replayTum(const Bundle& b, const TumSequence& seq, const ReplayOptions& o,
                       const std::function<void(size_t, size_t, double)>& progress) {
  if (const std::string why = o.problem(); !why.empty())
    throw Error("replay: " + why, {"units_per_m", "max_dt_s", "every", "find", "models"});
  const int32_t wanted = o.find.empty() ? -1 : o.store->classIndex(o.find);
  const CloudObserver observer(b, o.observe);
  ReplayResult r;
  r.explored.assign(static_cast<size_t>(b.cells()), 0);
  int64_t explored = 0;
  for (size_t f = 0; f < seq.frames.size(); f += static_cast<size_t>(o.every)) {
    const TumSequence::Frame& frame = seq.frames[f];
    ReplayFrame out;
    out.t = frame.t;
    out.depth = frame.depth;
    const TumSequence::Pose& pose = seq.nearest(frame.t, &out.pose_dt_s);
    out.pose = pose.tum;
    out.used = out.pose_dt_s <= o.max_dt_s;
    if (!out.used) {
      ++r.skipped;
      r.frames.push_back(out);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const PointCloud cloud = readDepthCloud(frame.depth, o.intrinsics, o.units_per_m);
    const Observation obs = observer.observe(cloud, pose.T, r.explored);
    for (const int32_t c : obs.new_cells) r.explored[static_cast<size_t>(c)] = 1;
    explored += static_cast<int64_t>(obs.new_cells.size());
    out.new_cells = static_cast<int64_t>(obs.new_cells.size());
    out.points_on_containers = obs.used;
    out.problem = obs.problem;
    out.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    out.explored_m2 = static_cast<double>(explored) * b.cellArea();
    bool found = false;
    if (o.store) {
      const auto t0 = std::chrono::steady_clock::now();
      MapRecognitionOptions mo = o.recognition;
      mo.segment.organized = cloud.organized();
      const MapRecognition rec = recognizeInMap(cloud, pose.T, &b, o.store, mo);
      for (size_t i = 0; i < rec.clusters.size(); ++i)
        out.detections.push_back(
            {rec.clusters[i].classification, rec.centroids_map[i], rec.clusters[i].points});
      found = wanted >= 0 && rec.firstOf(wanted) >= 0;
      out.recognition_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    ++r.used;
    r.largest_dt_s = std::max(r.largest_dt_s, out.pose_dt_s);
    r.frames.push_back(std::move(out));
    if (progress) progress(f + 1, seq.frames.size(), r.frames.back().explored_m2);
    if (found) {
      r.found_frame = static_cast<int64_t>(r.frames.size()) - 1;
      break;
    }
  }
  if (r.used == 0)
    throw Error("no frame has a ground-truth pose within max_dt_s (" + std::to_string(o.max_dt_s) +
                    " s; are the two lists of one recording?)",
                {"max_dt_s"});
  return r;
}

}  // namespace vantage
