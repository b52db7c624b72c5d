// Plots bake time against viewpoint × target pairs on log-log axes, one colour per backend, with
// the least-squares power law of each (time ∝ pairs^α), from the CSV bench_scaling.py writes.
// Usage: plot_scaling RESULTS.csv OUT.png   (CSV columns: backend,label,pairs,seconds)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/core/image.h"

using namespace vantage;

namespace {

using Series = std::map<std::string, std::vector<std::pair<double, double>>>;

/// The (pairs, seconds) points of each backend in the CSV `in` (header skipped; rows that are
/// short or not positive left out).
Series readSeries(std::istream& in) {
  Series series;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string backend, label, pairs, seconds;
    if (!std::getline(s, backend, ',') || !std::getline(s, label, ',') ||
        !std::getline(s, pairs, ',') || !std::getline(s, seconds, ','))
      continue;
    const double x = std::stod(pairs), y = std::stod(seconds);
    if (x > 0 && y > 0) series[backend].push_back({x, y});
  }
  return series;
}

/// The plot's layout (pixels) and its log10 ranges, whole decades around every point.
struct Axes {
  static constexpr int W = 900, H = 600, left = 90, right = 30, top = 60, bottom = 80;
  double lx0 = 1e300, lx1 = -1e300, ly0 = 1e300, ly1 = -1e300;
  double px(double lx) const { return left + (lx - lx0) / (lx1 - lx0) * (W - left - right); }
  double py(double ly) const { return H - bottom - (ly - ly0) / (ly1 - ly0) * (H - top - bottom); }
};
Axes axesFor(const Series& series) {
  Axes ax;
  double &lx0 = ax.lx0, &lx1 = ax.lx1, &ly0 = ax.ly0, &ly1 = ax.ly1;
  for (const auto& [b, pts] : series)
    for (const auto& [x, y] : pts) {
      lx0 = std::min(lx0, std::log10(x)), lx1 = std::max(lx1, std::log10(x));
      ly0 = std::min(ly0, std::log10(y)), ly1 = std::max(ly1, std::log10(y));
    }
  lx0 = std::floor(lx0), lx1 = std::ceil(lx1), ly0 = std::floor(ly0), ly1 = std::ceil(ly1);
  if (lx1 == lx0) lx1 += 1;
  if (ly1 == ly0) ly1 += 1;
  return ax;
}

/// Draws the decade grid lines and their labels.
void drawGrid(const Axes& ax, Image* img) {
  const int H = Axes::H, W = Axes::W, left = Axes::left, right = Axes::right, top = Axes::top,
            bottom = Axes::bottom;
  for (double d = ax.lx0; d <= ax.lx1; d += 1) {
    img->line(ax.px(d), top, ax.px(d), H - bottom, {220, 220, 220});
    char buf[16];
    std::snprintf(buf, sizeof buf, "1e%d", static_cast<int>(d));
    img->text(static_cast<int>(ax.px(d)) - 12, H - bottom + 8, buf, {0, 0, 0}, 2);
  }
  for (double d = ax.ly0; d <= ax.ly1; d += 1) {
    img->line(left, ax.py(d), W - right, ax.py(d), {220, 220, 220});
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g s", std::pow(10.0, d));
    img->text(left - 8 - Image::textWidth(buf, 2), static_cast<int>(ax.py(d)) - 7, buf, {0, 0, 0},
              2);
  }
}

/// Least squares on log10: log t = a + α log pairs (α = 1 when it is not determined).
void fitPowerLaw(const std::vector<std::pair<double, double>>& pts, double* alpha, double* a) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : pts) {
    const double u = std::log10(x), v = std::log10(y);
    n += 1, sx += u, sy += v, sxx += u * u, sxy += u * v;
  }
  *alpha = n > 1 && n * sxx - sx * sx > 0 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 1.0;
  *a = (sy - *alpha * sx) / n;
}

/// Draws backend number `si`'s points, fitted line and legend entry in colour `c`, and prints
/// "backend alpha 10^a points" on stdout.
void plotBackend(const Axes& ax, const std::string& backend,
                 const std::vector<std::pair<double, double>>& pts, int si, const Rgb& c,
                 Image* img) {
  const int left = Axes::left, top = Axes::top;
  double alpha = 0, a = 0;
  fitPowerLaw(pts, &alpha, &a);
  for (const auto& [x, y] : pts) {
    const double X = ax.px(std::log10(x)), Y = ax.py(std::log10(y));
    img->fillRect(static_cast<int>(X) - 4, static_cast<int>(Y) - 4, static_cast<int>(X) + 5,
                  static_cast<int>(Y) + 5, c);
  }
  double xa = 1e300, xb = -1e300;
  for (const auto& [x, y] : pts) xa = std::min(xa, std::log10(x)), xb = std::max(xb, std::log10(x));
  img->line(ax.px(xa), ax.py(a + alpha * xa), ax.px(xb), ax.py(a + alpha * xb), c, 2);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s: slope (alpha) %.2f, t = %.2g s at 1e8 pairs", backend.c_str(),
                alpha, std::pow(10.0, a + alpha * 8.0));
  img->fillRect(left + 10, top + 10 + 22 * si, left + 24, top + 24 + 22 * si, c);
  img->text(left + 32, top + 10 + 22 * si, buf, {0, 0, 0}, 2);
  std::cout << backend << " " << alpha << " " << std::pow(10.0, a) << " " << pts.size() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: plot_scaling RESULTS.csv OUT.png\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "plot_scaling: cannot read " << argv[1] << "\n";
    return 2;
  }
  const Series series = readSeries(in);
  if (series.empty()) {
    std::cerr << "plot_scaling: no rows in " << argv[1] << "\n";
    return 2;
  }
  const Axes ax = axesFor(series);
  Image img(Axes::W, Axes::H);
  drawGrid(ax, &img);
  const Rgb colours[] = {
      {31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}};
  int si = 0;
  for (const auto& [backend, pts] : series) {
    plotBackend(ax, backend, pts, si, colours[si % 5], &img);
    ++si;
  }
  img.text(10, 12, "vantage bake: visibility stage time vs viewpoint x target pairs (log-log)",
           {0, 0, 0}, 2);
  img.text(Axes::left, Axes::H - 40, "viewpoints (positions x K) x container cells", {0, 0, 0}, 2);
  try {
    img.writePng(argv[2]);
  } catch (const Error& e) {
    std::cerr << "plot_scaling: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
