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
  std::map<std::string, std::vector<std::pair<double, double>>> series;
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
  if (series.empty()) {
    std::cerr << "plot_scaling: no rows in " << argv[1] << "\n";
    return 2;
  }
  double lx0 = 1e300, lx1 = -1e300, ly0 = 1e300, ly1 = -1e300;
  for (const auto& [b, pts] : series)
    for (const auto& [x, y] : pts) {
      lx0 = std::min(lx0, std::log10(x)), lx1 = std::max(lx1, std::log10(x));
      ly0 = std::min(ly0, std::log10(y)), ly1 = std::max(ly1, std::log10(y));
    }
  lx0 = std::floor(lx0), lx1 = std::ceil(lx1), ly0 = std::floor(ly0), ly1 = std::ceil(ly1);
  if (lx1 == lx0) lx1 += 1;
  if (ly1 == ly0) ly1 += 1;
  const int W = 900, H = 600, left = 90, right = 30, top = 60, bottom = 80;
  Image img(W, H);
  auto px = [&](double lx) { return left + (lx - lx0) / (lx1 - lx0) * (W - left - right); };
  auto py = [&](double ly) { return H - bottom - (ly - ly0) / (ly1 - ly0) * (H - top - bottom); };
  for (double d = lx0; d <= lx1; d += 1) {
    img.line(px(d), top, px(d), H - bottom, {220, 220, 220});
    char buf[16];
    std::snprintf(buf, sizeof buf, "1e%d", static_cast<int>(d));
    img.text(static_cast<int>(px(d)) - 12, H - bottom + 8, buf, {0, 0, 0}, 2);
  }
  for (double d = ly0; d <= ly1; d += 1) {
    img.line(left, py(d), W - right, py(d), {220, 220, 220});
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g s", std::pow(10.0, d));
    img.text(left - 8 - Image::textWidth(buf, 2), static_cast<int>(py(d)) - 7, buf, {0, 0, 0}, 2);
  }
  const Rgb colours[] = {
      {31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}};
  int si = 0;
  for (const auto& [backend, pts] : series) {
    const Rgb c = colours[si % 5];
    // Least squares on log10: log t = a + α log pairs.
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : pts) {
      const double u = std::log10(x), v = std::log10(y);
      n += 1, sx += u, sy += v, sxx += u * u, sxy += u * v;
    }
    const double alpha =
        n > 1 && n * sxx - sx * sx > 0 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 1.0;
    const double a = (sy - alpha * sx) / n;
    for (const auto& [x, y] : pts) {
      const double X = px(std::log10(x)), Y = py(std::log10(y));
      img.fillRect(static_cast<int>(X) - 4, static_cast<int>(Y) - 4, static_cast<int>(X) + 5,
                   static_cast<int>(Y) + 5, c);
    }
    double xa = 1e300, xb = -1e300;
    for (const auto& [x, y] : pts)
      xa = std::min(xa, std::log10(x)), xb = std::max(xb, std::log10(x));
    img.line(px(xa), py(a + alpha * xa), px(xb), py(a + alpha * xb), c, 2);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s: slope (alpha) %.2f, t = %.2g s at 1e8 pairs",
                  backend.c_str(), alpha, std::pow(10.0, a + alpha * 8.0));
    img.fillRect(left + 10, top + 10 + 22 * si, left + 24, top + 24 + 22 * si, c);
    img.text(left + 32, top + 10 + 22 * si, buf, {0, 0, 0}, 2);
    std::cout << backend << " " << alpha << " " << std::pow(10.0, a) << " " << pts.size() << "\n";
    ++si;
  }
  img.text(10, 12, "vantage bake: visibility stage time vs viewpoint x target pairs (log-log)",
           {0, 0, 0}, 2);
  img.text(left, H - 40, "viewpoints (positions x K) x container cells", {0, 0, 0}, 2);
  try {
    img.writePng(argv[2]);
  } catch (const Error& e) {
    std::cerr << "plot_scaling: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
