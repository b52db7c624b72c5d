#include "vantage/sim/sim.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.h"
#include "vantage/core/image.h"

namespace vantage::sim {

Sensor idealSensor(const Bundle& b) {
  return [&b](int64_t v) { return b.visibility().row(v); };
}

Episode runEpisode(const Bundle& b, const Pose2& start, Policy policy, const RobotOptions& r,
                   int max_steps, const Sensor& sensor, int give_up_after, const StopFn& stop) {
  SessionOptions so;
  so.policy = policy;
  so.robot = r;
  so.give_up_after = give_up_after;
  return runEpisode(b, start, so, max_steps, sensor, stop);
}

Episode runEpisode(const Bundle& b, const Pose2& start, const SessionOptions& so, int max_steps,
                   const Sensor& sensor, const StopFn& stop) {
  Episode e;
  e.policy = policyName(so.policy);
  e.start = start;
  e.first_seen_s.assign(static_cast<size_t>(b.cells()), std::numeric_limits<double>::infinity());
  SearchSession session(b, so);
  Pose2 pose = start;
  const Sensor see = sensor ? sensor : idealSensor(b);
  int64_t seen = 0;
  for (int step = 0; step < max_steps; ++step) {
    const Plan plan = session.next(pose);
    if (plan.done()) {
      e.end_reason = noneReasonText(plan.decision.why_none);
      break;
    }
    const Decision& d = plan.decision;
    e.time_s += d.time_s;
    e.path_m += d.path_m;
    pose = plan.view;
    const std::vector<int32_t> cells = see(d.viewpoint);
    for (const int32_t c : cells)
      if (std::isinf(e.first_seen_s[c])) {
        e.first_seen_s[c] = e.time_s;
        ++seen;
      }
    e.given_up += static_cast<int64_t>(session.taken(d.viewpoint, cells).given_up.size());
    e.steps.push_back({pose.x_m, pose.y_m, pose.yaw_rad, e.time_s,
                       static_cast<double>(seen) / b.cells(), plan.path_cells, d.viewpoint});
    if (stop) {
      e.end_reason = stop(d.viewpoint);
      if (!e.end_reason.empty()) break;
    }
  }
  if (e.end_reason.empty()) e.end_reason = "stopped after " + std::to_string(max_steps) + " views";
  e.coverage = static_cast<double>(seen) / b.cells();
  return e;
}

FindStats findStats(const std::vector<double>& times, const std::vector<double>& prior,
                    double horizon_s) {
  FindStats f;
  f.horizon_s = horizon_s;
  std::vector<std::pair<double, double>> seen;  // (time, mass)
  double mass = 0, weighted = 0, total = 0;
  for (size_t c = 0; c < times.size() && c < prior.size(); ++c) {
    total += prior[c];
    if (prior[c] <= 0) continue;
    if (!std::isfinite(times[c])) {
      f.unseen_mass += prior[c];
      continue;
    }
    seen.push_back({times[c], prior[c]});
    mass += prior[c];
    weighted += prior[c] * times[c];
    if (times[c] <= horizon_s) f.found_within_horizon += prior[c];
  }
  if (total > 0) {
    f.unseen_mass /= total;
    f.found_within_horizon /= total;
  }
  if (mass <= 0) return f;
  f.expected_s = weighted / mass;
  std::sort(seen.begin(), seen.end());
  const auto quantile = [&](double q) {
    double acc = 0;
    for (const auto& [t, m] : seen) {
      acc += m;
      if (acc >= q * mass * (1 - 1e-12)) return t;
    }
    return seen.back().first;
  };
  f.median_s = quantile(0.5);
  f.p90_s = quantile(0.9);
  return f;
}

std::vector<double> clairvoyantTimes(const Bundle& b, const Pose2& start, const RobotOptions& r) {
  const TravelTimes tt = travelTimes(b, start);
  std::vector<double> best(static_cast<size_t>(b.cells()), std::numeric_limits<double>::infinity());
  const PackedRows v = b.visibility();
  for (int64_t vp = 0; vp < b.viewpoints(); ++vp) {
    if (!std::isfinite(tt.distance_m[b.cell_of_position[b.positionOf(vp)]])) continue;
    const double t = viewpointTime(b, tt, start, vp, r, 0.0);
    v.forEach(vp, [&](int32_t c) { best[c] = std::min(best[c], t); });
  }
  return best;
}

std::vector<double> findCurve(const std::vector<double>& times, const std::vector<double>& prior,
                              const std::vector<double>& at) {
  std::vector<double> p(at.size(), 0.0);
  for (size_t c = 0; c < times.size() && c < prior.size(); ++c)
    for (size_t k = 0; k < at.size(); ++k)
      if (times[c] <= at[k]) p[k] += prior[c];
  return p;
}

std::vector<std::pair<std::string, Pose2>> farApartStarts(const Bundle& b, bool largest_region) {
  auto pose_of = [&](int32_t cell) {
    const int32_t p = b.position_of_cell[cell];
    return Pose2{b.positions[p][0], b.positions[p][1], 0.0};
  };
  // The largest region: travel times from each position not reached yet, the most reached kept.
  std::vector<uint8_t> in_largest;
  if (largest_region) {
    std::vector<uint8_t> done(b.positions.size(), 0);
    size_t most = 0;
    for (size_t p = 0; p < b.positions.size(); ++p) {
      if (done[p]) continue;
      const TravelTimes t = travelTimes(b, pose_of(b.cell_of_position[p]));
      std::vector<uint8_t> here(b.positions.size(), 0);
      size_t n = 0;
      for (size_t q = 0; q < b.positions.size(); ++q)
        if (std::isfinite(t.distance_m[b.cell_of_position[q]])) here[q] = done[q] = 1, ++n;
      if (n > most) {
        most = n;
        in_largest = here;
      }
    }
  }
  int32_t a = -1;
  double best = 1e300;
  for (size_t p = 0; p < b.positions.size(); ++p) {
    if (!in_largest.empty() && !in_largest[p]) continue;
    const double d = (b.positions[p][0] - b.origin_x_m) + (b.positions[p][1] - b.origin_y_m);
    if (d < best) {
      best = d;
      a = b.cell_of_position[p];
    }
  }
  const TravelTimes ta = travelTimes(b, pose_of(a));
  int32_t bb = a;
  for (size_t c = 0; c < ta.distance_m.size(); ++c)
    if (std::isfinite(ta.distance_m[c]) && ta.distance_m[c] > ta.distance_m[bb])
      bb = static_cast<int32_t>(c);
  const TravelTimes tb = travelTimes(b, pose_of(bb));
  int32_t cc = a;
  double far = -1;
  for (size_t c = 0; c < ta.distance_m.size(); ++c) {
    const double d = std::min(ta.distance_m[c], tb.distance_m[c]);
    if (std::isfinite(d) && d > far) {
      far = d;
      cc = static_cast<int32_t>(c);
    }
  }
  return {{"A", pose_of(a)}, {"B", pose_of(bb)}, {"C", pose_of(cc)}};
}

namespace {
const Rgb kSeries[] = {
    {214, 39, 40}, {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {148, 103, 189}};
}

/// The potential location map as a picture: free white, unknown grey, occupied dark, container
/// cells green; px/py map world metres to pixels.
struct MapCanvas {
  MapCanvas(const Bundle& b, int top, int bottom)
      : g(b.potential),
        scale(std::max(1, std::min(6, 900 / std::max(1, b.potential.width)))),
        top(top),
        img(g.width * scale, g.height * scale + top + bottom) {
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        Rgb c{205, 205, 205};
        if (g.at(i, j) == OccupancyGrid2D::Cell::kFree) c = {255, 255, 255};
        if (g.at(i, j) == OccupancyGrid2D::Cell::kOccupied) c = {60, 60, 60};
        img.fillRect(i * scale, top + (g.height - 1 - j) * scale, (i + 1) * scale,
                     top + (g.height - j) * scale, c);
      }
    const float* t = b.targets.as<float>();
    for (int64_t c = 0; c < b.cells(); ++c) cell(t[4 * c], t[4 * c + 1], {60, 170, 70});
  }
  double px(double x) const { return (x - g.origin_x_m) / g.resolution_m * scale; }
  double py(double y) const {
    return top + (g.height - (y - g.origin_y_m) / g.resolution_m) * scale;
  }
  /// Fills the map cell centred at (x, y).
  void cell(double x, double y, Rgb c) {
    const double h = g.resolution_m / 2;
    img.fillRect(static_cast<int>(px(x - h)), static_cast<int>(py(y + h)),
                 static_cast<int>(px(x + h)) + 1, static_cast<int>(py(y - h)) + 1, c);
  }
  const OccupancyGrid2D& g;
  int scale, top;
  Image img;
};

void plotPaths(const Bundle& b, const std::vector<const Episode*>& episodes,
               const std::string& title, const std::string& png) {
  const int top = 40, legend = 24 * static_cast<int>(episodes.size()) + 10;
  MapCanvas m(b, top, legend);
  const auto& g = m.g;
  const int scale = m.scale;
  Image& img = m.img;
  auto px = [&](double x) { return m.px(x); };
  auto py = [&](double y) { return m.py(y); };
  auto cellXY = [&](int32_t cell) {
    return std::array<double, 2>{b.origin_x_m + (cell % b.grid_width + 0.5) * b.stride_m,
                                 b.origin_y_m + (cell / b.grid_width + 0.5) * b.stride_m};
  };
  for (size_t e = 0; e < episodes.size(); ++e) {
    const Rgb col = kSeries[e % 5];
    for (const Step& s : episodes[e]->steps) {
      for (size_t n = 1; n < s.path.size(); ++n) {
        const auto a = cellXY(s.path[n - 1]), c = cellXY(s.path[n]);
        img.line(px(a[0]), py(a[1]), px(c[0]), py(c[1]), col, 2);
      }
      // The view: a dot and a short heading tick.
      img.fillRect(static_cast<int>(px(s.x_m)) - 3, static_cast<int>(py(s.y_m)) - 3,
                   static_cast<int>(px(s.x_m)) + 4, static_cast<int>(py(s.y_m)) + 4, col);
      img.line(px(s.x_m), py(s.y_m), px(s.x_m + 0.4 * std::cos(s.yaw_rad)),
               py(s.y_m + 0.4 * std::sin(s.yaw_rad)), col, 1);
    }
    const Pose2& st = episodes[e]->start;
    img.fillRect(static_cast<int>(px(st.x_m)) - 5, static_cast<int>(py(st.y_m)) - 5,
                 static_cast<int>(px(st.x_m)) + 6, static_cast<int>(py(st.y_m)) + 6, {0, 0, 0});
    const int ly = g.height * scale + top + 8 + 24 * static_cast<int>(e);
    img.fillRect(10, ly, 40, ly + 12, col);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: %d views, %.0f s, %.1f m, %.0f%%",
                  episodes[e]->policy.c_str(), static_cast<int>(episodes[e]->steps.size()),
                  episodes[e]->time_s, episodes[e]->path_m, 100 * episodes[e]->coverage);
    img.text(50, ly, buf, {0, 0, 0}, 2);
  }
  img.text(8, 10, title, {0, 0, 0}, 2);
  img.writePng(png);
}

void plotBars(const std::string& title, const std::vector<std::string>& groups,
              const std::vector<std::string>& series,
              const std::vector<std::vector<double>>& values, const std::string& unit,
              const std::string& png) {
  const int W = 160 * static_cast<int>(groups.size()) + 140, H = 420, left = 70, bottom = 60,
            top = 50;
  Image img(W, H);
  double vmax = 0;
  for (const auto& g : values)
    for (double v : g)
      if (std::isfinite(v)) vmax = std::max(vmax, v);
  if (vmax <= 0) vmax = 1;
  const double plot_h = H - bottom - top;
  for (int t = 0; t <= 4; ++t) {
    const int y = H - bottom - static_cast<int>(plot_h * t / 4);
    img.fillRect(left, y, W - 20, y + 1, {220, 220, 220});
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", vmax * t / 4);
    img.text(left - 8 - Image::textWidth(buf, 1), y - 4, buf, {0, 0, 0}, 1);
  }
  const int group_w = (W - left - 40) / std::max<int>(1, static_cast<int>(groups.size()));
  const int bar_w = std::max(4, (group_w - 30) / std::max<int>(1, static_cast<int>(series.size())));
  // Long group names (policy names) all in the small font, so they do not run into each other.
  int label_scale = 2;
  for (const auto& g : groups)
    if (Image::textWidth(g, 2) > group_w - 12) label_scale = 1;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const int gx = left + 15 + static_cast<int>(gi) * group_w;
    for (size_t si = 0; si < series.size(); ++si) {
      const double v = values[gi][si];
      if (!std::isfinite(v)) continue;
      const int h = static_cast<int>(plot_h * v / vmax);
      img.fillRect(gx + static_cast<int>(si) * bar_w, H - bottom - h,
                   gx + static_cast<int>(si + 1) * bar_w - 3, H - bottom, kSeries[si % 5]);
    }
    img.text(gx + 10, H - bottom + 8, groups[gi], {0, 0, 0}, label_scale);
  }
  // Legend entries 190 px apart, closer where that would run past the right edge.
  const int legend_step =
      std::min(190, (W - left) / std::max<int>(1, static_cast<int>(series.size())));
  for (size_t si = 0; si < series.size(); ++si) {
    const int lx = left + static_cast<int>(si) * legend_step;
    img.fillRect(lx, H - 24, lx + 14, H - 12, kSeries[si % 5]);
    img.text(lx + 20, H - 24, series[si], {0, 0, 0}, 1);
  }
  img.text(8, 10, title, {0, 0, 0}, 2);
  img.text(8, 32, unit, {0, 0, 0}, 1);
  img.writePng(png);
}

void plotObservation(const Bundle& b, const std::vector<uint8_t>& explored_before,
                     const std::vector<int32_t>& seen, const Pose2& robot, const std::string& title,
                     const std::string& png) {
  const int top = 40;
  MapCanvas m(b, top, 58);
  const float* t = b.targets.as<float>();
  for (size_t c = 0; c < explored_before.size(); ++c)
    if (explored_before[c]) m.cell(t[4 * c], t[4 * c + 1], {150, 150, 220});  // seen before
  for (const int32_t c : seen)
    m.cell(t[4 * c], t[4 * c + 1],
           explored_before.empty() || !explored_before[static_cast<size_t>(c)]
               ? Rgb{214, 39, 40}     // new in this frame
               : Rgb{120, 60, 160});  // seen again
  const double x = m.px(robot.x_m), y = m.py(robot.y_m);
  m.img.fillRect(static_cast<int>(x) - 5, static_cast<int>(y) - 5, static_cast<int>(x) + 6,
                 static_cast<int>(y) + 6, {0, 0, 0});
  m.img.line(x, y, m.px(robot.x_m + 0.6 * std::cos(robot.yaw_rad)),
             m.py(robot.y_m + 0.6 * std::sin(robot.yaw_rad)), {0, 0, 0}, 2);
  m.img.text(10, 12, title, {0, 0, 0}, 2);
  int ly = m.img.height() - 48;
  const std::pair<Rgb, const char*> legend[] = {{{60, 170, 70}, "container"},
                                                {{214, 39, 40}, "new in this frame"},
                                                {{120, 60, 160}, "seen again"},
                                                {{150, 150, 220}, "explored before"}};
  int lx = 10;
  for (const auto& [c, label] : legend) {
    if (lx + 40 + Image::textWidth(label, 2) > m.img.width()) {
      lx = 10;
      ly += 24;
    }
    m.img.fillRect(lx, ly, lx + 16, ly + 12, c);
    m.img.text(lx + 22, ly, label, {0, 0, 0}, 2);
    lx += 40 + Image::textWidth(label, 2);
  }
  m.img.writePng(png);
}

}  // namespace vantage::sim
