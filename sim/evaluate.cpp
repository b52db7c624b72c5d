// Policy comparisons on the expected time to find (evaluate.h).
#include "vantage/sim/evaluate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "vantage/core/image.h"
#include "vantage/runtime/search.h"

namespace vantage::sim {

std::vector<Pose2> stratifiedStarts(const Bundle& b, const Pose2& from, int n, uint64_t seed) {
  const TravelTimes tt = travelTimes(b, from);
  const int per = std::max(1, static_cast<int>(std::lround(1.0 / b.stride_m)));
  const int bw = (b.grid_width + per - 1) / per;
  // (serpentine block key, position) for every reachable position.
  std::vector<std::pair<int64_t, int64_t>> order;
  for (int64_t p = 0; p < static_cast<int64_t>(b.positions.size()); ++p) {
    const int32_t g = b.cell_of_position[static_cast<size_t>(p)];
    if (!std::isfinite(tt.distance_m[g])) continue;
    const int by = g / b.grid_width / per, bx = g % b.grid_width / per;
    const int64_t key = static_cast<int64_t>(by) * bw + (by % 2 ? bw - 1 - bx : bx);
    order.push_back({key * static_cast<int64_t>(b.positions.size()) + p, p});
  }
  std::sort(order.begin(), order.end());
  std::vector<Pose2> starts;
  if (order.empty() || n <= 0) return starts;
  n = std::min<int>(n, static_cast<int>(order.size()));
  std::mt19937_64 rng(seed);
  for (int s = 0; s < n; ++s) {
    const size_t lo = order.size() * s / n, hi = order.size() * (s + 1) / n;
    const size_t at = std::uniform_int_distribution<size_t>(lo, hi - 1)(rng);
    const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    const auto& xy = b.positions[static_cast<size_t>(order[at].second)];
    starts.push_back({xy[0], xy[1], yaw});
  }
  return starts;
}

std::array<double, 3> bootstrapMean(const std::vector<double>& values, uint64_t seed,
                                    int resamples) {
  if (values.empty()) return {NAN, NAN, NAN};
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, values.size() - 1);
  std::vector<double> means(static_cast<size_t>(resamples));
  for (double& m : means) {
    double sum = 0;
    for (size_t k = 0; k < values.size(); ++k) sum += values[pick(rng)];
    m = sum / values.size();
  }
  std::sort(means.begin(), means.end());
  const auto q = [&](double f) {
    return means[std::min(means.size() - 1, static_cast<size_t>(f * (means.size() - 1) + 0.5))];
  };
  return {mean, q(0.025), q(0.975)};
}

void plotFindCurves(const std::string& title, const std::vector<double>& t_s,
                    const std::vector<std::pair<std::string, std::vector<double>>>& series,
                    const std::string& png) {
  const int W = 900, H = 520, left = 70, right = 30, top = 50, bottom = 60 + 22 * 0;
  const int legend = 24 * static_cast<int>(series.size()) + 10;
  Image img(W, H + legend);
  const double tmax = t_s.empty() ? 1 : t_s.back();
  const auto px = [&](double t) { return left + (W - left - right) * t / tmax; };
  const auto py = [&](double p) { return top + (H - top - bottom) * (1 - p); };
  for (int k = 0; k <= 4; ++k) {  // grid: probability quarters, time fifths
    img.fillRect(left, static_cast<int>(py(k / 4.0)), W - right, static_cast<int>(py(k / 4.0)) + 1,
                 {220, 220, 220});
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", k / 4.0);
    img.text(left - 8 - Image::textWidth(buf, 1), static_cast<int>(py(k / 4.0)) - 4, buf, {0, 0, 0},
             1);
  }
  for (int k = 0; k <= 5; ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", tmax * k / 5);
    img.text(static_cast<int>(px(tmax * k / 5)) - Image::textWidth(buf, 1) / 2, H - bottom + 8, buf,
             {0, 0, 0}, 1);
  }
  img.text(W / 2 - 100, H - bottom + 28, "time since the start (s)", {0, 0, 0}, 1);
  const Rgb colours[] = {
      {214, 39, 40}, {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {148, 103, 189}};
  for (size_t s = 0; s < series.size(); ++s) {
    const Rgb c = colours[s % 5];
    const auto& p = series[s].second;
    for (size_t k = 1; k < t_s.size() && k < p.size(); ++k)
      img.line(px(t_s[k - 1]), py(p[k - 1]), px(t_s[k]), py(p[k]), c, 2);
    const int ly = H + 8 + 24 * static_cast<int>(s);
    img.fillRect(left, ly, left + 30, ly + 12, c);
    img.text(left + 40, ly, series[s].first, {0, 0, 0}, 2);
  }
  img.text(8, 10, title, {0, 0, 0}, 2);
  img.writePng(png);
}

}  // namespace vantage::sim
