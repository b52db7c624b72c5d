// The coverage ceiling: which container cells some reachable viewpoint sees, and why the others
// are never seen (cell by cell, the frustum tests of the bake without the rays).
#include "vantage/precompute/coverage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/kernels/camera.h"
#include "vantage/kernels/visibility.h"
#include "vantage/precompute/visibility.h"

namespace vantage {

const char* unseenName(Unseen u) {
  switch (u) {
    case Unseen::kCutOff:
      return "cut_off";
    case Unseen::kAboveCamera:
      return "above_camera";
    case Unseen::kOutOfRange:
      return "out_of_range";
    case Unseen::kOutsideFrustum:
      return "outside_frustum";
    case Unseen::kOccluded:
      return "occluded";
  }
  return "?";
}

namespace {

/// Navigable positions reachable from the starts (or in the largest region): 4-connected on the
/// viewpoint grid, as the runtime's Dijkstra moves (diagonals need both side cells free).
std::vector<uint8_t> reachablePositions(const Viewpoints& vps,
                                        const std::vector<int32_t>& position_of,
                                        const std::vector<std::array<double, 2>>& starts,
                                        std::string* region) {
  const int W = vps.grid_width, H = vps.grid_height;
  std::vector<int32_t> component(vps.positions.size(), -1);
  std::vector<int64_t> size;
  for (size_t seed = 0; seed < vps.positions.size(); ++seed) {
    if (component[seed] >= 0) continue;
    const auto id = static_cast<int32_t>(size.size());
    size.push_back(0);
    std::deque<int32_t> queue{static_cast<int32_t>(seed)};
    component[seed] = id;
    while (!queue.empty()) {
      const int32_t p = queue.front();
      queue.pop_front();
      ++size.back();
      const int u = vps.cell[p] % W, w = vps.cell[p] / W;
      const int du[4] = {1, -1, 0, 0}, dw[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int x = u + du[k], y = w + dw[k];
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        const int32_t q = position_of[static_cast<size_t>(y) * W + x];
        if (q < 0 || component[q] >= 0) continue;
        component[q] = id;
        queue.push_back(q);
      }
    }
  }
  std::vector<uint8_t> keep_component(size.size(), 0);
  int found = 0;
  for (const auto& s : starts) {
    // The nearest navigable position within 1 m (the bake's robot radius may differ from the
    // mapping robot's, which placed the start).
    double best = 1.0;
    int32_t at = -1;
    for (size_t p = 0; p < vps.positions.size(); ++p) {
      const double d = std::hypot(vps.positions[p][0] - s[0], vps.positions[p][1] - s[1]);
      if (d < best) {
        best = d;
        at = static_cast<int32_t>(p);
      }
    }
    if (at >= 0) {
      keep_component[component[at]] = 1;
      ++found;
    }
  }
  if (found == 0) {
    const auto largest = std::max_element(size.begin(), size.end()) - size.begin();
    if (!size.empty()) keep_component[largest] = 1;
    *region = starts.empty() ? "the largest navigable region"
                             : "the largest navigable region (no start pose is within 1 m of a "
                               "navigable position)";
  } else {
    *region = "the regions of " + std::to_string(found) + " start pose" + (found > 1 ? "s" : "");
  }
  std::vector<uint8_t> reachable(vps.positions.size(), 0);
  for (size_t p = 0; p < vps.positions.size(); ++p) reachable[p] = keep_component[component[p]];
  return reachable;
}

std::string percent(double f) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0) << 100 * f << "%";
  return s.str();
}

std::string metres(double m, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << m;
  return s.str();
}

}  // namespace

namespace {

/// Each container's visible cells and its unseen ones by cause, and the totals.
void tallyByContainer(const ContainerResult& cr, const std::vector<int8_t>& cause,
                      const BakeOptions& opt, CoverageReport* rp) {
  CoverageReport& r = *rp;
  const Targets& t = cr.targets;
  const auto n = static_cast<int64_t>(t.points.size());
  r.cell_area_m2 = cr.containers.empty() || cr.total_area_m2 <= 0 || n == 0
                       ? 0.0
                       : cr.total_area_m2 / static_cast<double>(n);
  for (const auto& k : cr.containers) {
    ContainerCoverage cc;
    cc.id = k.id;
    cc.name = k.name;
    cc.cls = k.cls;
    cc.cells = k.target_count;
    for (int64_t c = k.first_target; c < k.first_target + k.target_count && c < n; ++c) {
      if (cause[c] < 0) {
        ++cc.visible;
      } else {
        ++cc.unseen[cause[c]];
        if (cause[c] == static_cast<int8_t>(Unseen::kAboveCamera))
          r.highest_unseen_top_m =
              std::max(r.highest_unseen_top_m, static_cast<double>(t.points[c][2]) - opt.floor());
      }
    }
    r.visible += cc.visible;
    for (int i = 0; i < kUnseenCauses; ++i) r.unseen[i] += cc.unseen[i];
    r.containers.push_back(std::move(cc));
  }
}

}  // namespace

CoverageReport coverageCeiling(const ContainerResult& cr, const Viewpoints& vps,
                               const PackedRows& vt, const BakeOptions& opt,
                               const std::vector<std::array<double, 2>>& starts) {
  CoverageReport r;
  const Targets& t = cr.targets;
  const auto n = static_cast<int64_t>(t.points.size());
  r.cells = n;
  r.positions = static_cast<int64_t>(vps.positions.size());
  const int W = vps.grid_width, H = vps.grid_height;
  std::vector<int32_t> position_of(static_cast<size_t>(W) * H, -1);
  for (size_t p = 0; p < vps.positions.size(); ++p)
    position_of[static_cast<size_t>(vps.cell[p])] = static_cast<int32_t>(p);
  const std::vector<uint8_t> reachable = reachablePositions(vps, position_of, starts, &r.region);
  r.positions_reachable = std::count(reachable.begin(), reachable.end(), 1);
  const int O = vps.orientations();

  // The bake's own frustum test, without the rays.
  const std::vector<kernels::CameraAxes> axes = orientationAxes(vps, opt);
  const kernels::PairTest test = pairTest(opt, axes);
  const double camera_z = opt.floor() + opt.camera_height_m;
  const int window = static_cast<int>(std::ceil(test.reach_m / vps.stride_m)) + 1;

  // -1: visible; otherwise the cause.
  std::vector<int8_t> cause(static_cast<size_t>(n), -1);
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 64), [&](const auto& range) {
    for (int64_t c = range.begin(); c != range.end(); ++c) {
      const bool any_view = vt.count(c) > 0;
      if (any_view &&
          vt.any(c, [&](int32_t v) { return reachable[static_cast<size_t>(v / O)] != 0; }))
        continue;
      if (any_view) {
        cause[c] = static_cast<int8_t>(Unseen::kCutOff);
        continue;
      }
      const auto& tp = t.points[c];
      const double target[3] = {tp[0], tp[1], tp[2]};
      if (target[2] >= camera_z) {
        cause[c] = static_cast<int8_t>(Unseen::kAboveCamera);
        continue;
      }
      // The best any navigable position achieves: 0 nothing in range, 1 in range (edge-on),
      // 2 above the incidence limit, 3 in an unreachable view's frustum, 4 in a reachable one's.
      int best = 0;
      const int u0 = static_cast<int>(std::floor((target[0] - vps.origin_x_m) / vps.stride_m));
      const int w0 = static_cast<int>(std::floor((target[1] - vps.origin_y_m) / vps.stride_m));
      for (int w = std::max(0, w0 - window); w <= std::min(H - 1, w0 + window) && best < 4; ++w)
        for (int u = std::max(0, u0 - window); u <= std::min(W - 1, u0 + window) && best < 4; ++u) {
          const int32_t p = position_of[static_cast<size_t>(w) * W + u];
          if (p < 0) continue;
          const double cam[3] = {vps.positions[p][0], vps.positions[p][1], camera_z};
          const double v[3] = {target[0] - cam[0], target[1] - cam[1], target[2] - cam[2]};
          const double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
          if (d2 > test.reach_m * test.reach_m ||
              d2 < opt.camera.min_range_m * opt.camera.min_range_m)
            continue;
          best = std::max(best, 1);
          if (-v[2] < test.sin_incidence * std::sqrt(d2)) continue;
          best = std::max(best, 2);
          kernels::PairRay ray;
          if (!kernels::pairFrustum(test, cam, target, &ray)) continue;
          best = std::max(best, reachable[p] ? 4 : 3);
        }
      static const Unseen by_best[5] = {Unseen::kOutOfRange, Unseen::kAboveCamera,
                                        Unseen::kOutsideFrustum, Unseen::kCutOff,
                                        Unseen::kOccluded};
      cause[c] = static_cast<int8_t>(by_best[best]);
    }
  });

  tallyByContainer(cr, cause, opt, &r);
  return r;
}

std::vector<std::string> CoverageReport::adviceOptions() {
  return {"camera_height_m", "camera_pitch_down_deg", "tilts_deg",       "max_range_m",
          "robot_radius_m",  "viewpoint_stride_m",    "unknown_occludes"};
}

std::vector<std::string> CoverageReport::advice(const BakeOptions& o) const {
  std::vector<std::pair<int64_t, std::string>> items;
  for (int i = 0; i < kUnseenCauses; ++i) {
    if (!unseen[i]) continue;
    const double share = cells ? static_cast<double>(unseen[i]) / cells : 0.0;
    std::string what = metres(unseen[i] * cell_area_m2, 2) + " m² (" + percent(share) + ") ";
    switch (static_cast<Unseen>(i)) {
      case Unseen::kCutOff:
        what += "seen only from regions cut off from the start (robot_radius_m " +
                metres(o.robot_radius_m) + " m closes a passage?): lower robot_radius_m";
        break;
      case Unseen::kAboveCamera:
        what += "above or level with the camera (camera_height_m " + metres(o.camera_height_m) +
                " m; unseen tops up to " + metres(highest_unseen_top_m) +
                " m): raise camera_height_m above them";
        break;
      case Unseen::kOutOfRange:
        what += "out of depth range from every navigable cell: raise the camera's max_range_m (" +
                metres(o.camera.max_range_m, 1) + " m) or lower robot_radius_m (" +
                metres(o.robot_radius_m) + " m) to get closer";
        break;
      case Unseen::kOutsideFrustum:
        what += "never inside the image (camera_pitch_down_deg " +
                metres(o.camera_pitch_down_deg, 0) +
                "°): change camera_pitch_down_deg or add tilts_deg";
        break;
      case Unseen::kOccluded:
        what += "occluded from every reachable view: a finer viewpoint_stride_m (" +
                metres(o.viewpoint_stride_m) +
                " m) or a smaller robot_radius_m gets around "
                "obstacles; unknown space occludes (unknown_occludes) where the map has gaps";
        break;
    }
    items.emplace_back(unseen[i], what);
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (auto& [_, s] : items) out.push_back(std::move(s));
  return out;
}

std::string CoverageReport::json() const {
  auto causes = [&](const std::array<int64_t, kUnseenCauses>& u) {
    nlohmann::json j = nlohmann::json::object();
    for (int i = 0; i < kUnseenCauses; ++i)
      j[unseenName(static_cast<Unseen>(i))] = {{"cells", u[i]}, {"area_m2", u[i] * cell_area_m2}};
    return j;
  };
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : containers)
    list.push_back({{"id", c.id},
                    {"name", c.name},
                    {"class", c.cls},
                    {"cells", c.cells},
                    {"visible_cells", c.visible},
                    {"ceiling", c.cells ? static_cast<double>(c.visible) / c.cells : 1.0},
                    {"unseen", causes(c.unseen)}});
  return nlohmann::json{{"ceiling", ceiling()},
                        {"cells", cells},
                        {"visible_cells", visible},
                        {"area_m2", cells * cell_area_m2},
                        {"visible_area_m2", visible * cell_area_m2},
                        {"reachable_region", region},
                        {"positions", positions},
                        {"positions_reachable", positions_reachable},
                        {"unseen", causes(unseen)},
                        {"containers", list}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace vantage
