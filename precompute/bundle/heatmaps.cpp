// Heatmaps of viewpoint strength over the potential location map (paper Fig. 4), as PNG.
#include "heatmaps.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "vantage/core/bundle_format.h"
#include "vantage/core/image.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

/// The potential location map as an RGB picture, `scale` pixels per cell, y up.
Image potentialImage(const PotentialMap& p, int scale) {
  Image img(p.width * scale, p.height * scale);
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i) {
      Rgb c{205, 205, 205};
      switch (p.cells[p.at(i, j)]) {
        case PotentialMap::Cell::kFree:
          c = {255, 255, 255};
          break;
        case PotentialMap::Cell::kOccupied:
          c = {40, 40, 40};
          break;
        case PotentialMap::Cell::kContainer:
          c = {40, 170, 60};
          break;
        default:
          break;
      }
      const int y = (p.height - 1 - j) * scale;
      img.fillRect(i * scale, y, (i + 1) * scale, y + scale, c);
    }
  return img;
}

std::string fixed(double v, int d) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(d) << v;
  return s.str();
}

/// Pixels per potential map cell in a heatmap.
int heatmapScale(const PotentialMap& p) {
  return std::max(1, std::min(8, 900 / std::max(1, p.width)));
}

/// One heatmap: `values` (one per viewpoint grid cell) over `base` (potentialImage(p,
/// heatmapScale(p))), a colour bar (0 .. vmax) and a title.
void drawHeatmap(const fs::path& path, const Image& base, const PotentialMap& p,
                 const Viewpoints& vps, const float* values, float vmax, const std::string& title) {
  const int scale = heatmapScale(p);
  const int bar_w = 120, top = 40;
  Image img(base.width() + bar_w, base.height() + top + 10);
  img.paste(base, 0, top);
  const double px_per_m = scale / p.resolution_m;
  const int cell_px = std::max(1, static_cast<int>(std::lround(vps.stride_m * px_per_m)));
  for (size_t q = 0; q < vps.positions.size(); ++q) {
    const float v = values[vps.cell[q]];
    if (!std::isfinite(v)) continue;  // no viewpoint here; 0 is drawn (navigable, sees nothing)
    const int x = static_cast<int>(
        std::lround((vps.positions[q][0] - p.origin_x_m - vps.stride_m / 2) * px_per_m));
    const int y =
        base.height() - static_cast<int>(std::lround(
                            (vps.positions[q][1] - p.origin_y_m + vps.stride_m / 2) * px_per_m));
    img.fillRect(x, y + top, x + cell_px, y + top + cell_px, colormap(vmax > 0 ? v / vmax : 0));
  }
  img.text(8, 10, title, {0, 0, 0}, 2);
  // Colour bar: bottom 0, top vmax, labelled as the fraction of all container area seen.
  const int bx = base.width() + 20, by0 = top + 10, by1 = top + std::max(120, base.height() - 10);
  for (int y = by0; y < by1; ++y)
    img.fillRect(bx, y, bx + 20, y + 1, colormap(1.0 - static_cast<double>(y - by0) / (by1 - by0)));
  for (int t = 0; t <= 4; ++t) {
    const int y = by1 - (by1 - by0) * t / 4;
    img.fillRect(bx + 20, y, bx + 26, y + 1, {0, 0, 0});
    img.text(bx + 30, y - 6, fixed(vmax * t / 4.0, 3), {0, 0, 0}, 1);
  }
  img.text(bx - 4, by0 - 14, "S", {0, 0, 0}, 1);
  img.writePng(path);
}

}  // namespace

std::vector<std::string> writeHeatmaps(const fs::path& dir, const PotentialMap& p,
                                       const Viewpoints& vps, const Strengths& s, bool tilted) {
  // One colour scale for all (the fused maximum), as in the paper's Fig. 4.
  float vmax = 0;
  for (float v : s.fused)
    if (std::isfinite(v)) vmax = std::max(vmax, v);
  const size_t plane = static_cast<size_t>(s.width) * s.height;
  std::vector<std::string> pngs(static_cast<size_t>(s.orientations) + 1);
  const Image base = potentialImage(p, heatmapScale(p));  // drawn once, under every heatmap
  // One PNG per orientation, and the fused one last; drawn and compressed in parallel.
  tbb::parallel_for(0, s.orientations + 1, [&](int o) {
    if (o == s.orientations) {
      pngs[o] = bundle::files::kHeatmapFused;
      drawHeatmap(dir / pngs[o], base, p, vps, s.fused.data(), vmax,
                  "best of " + std::to_string(s.orientations) + " orientations");
      return;
    }
    const int yaw_deg = static_cast<int>(std::lround(vps.yaw_rad[o] * 180 / M_PI));
    const int tilt_deg = static_cast<int>(std::lround(vps.tilt_rad[o] * 180 / M_PI));
    std::string title = "yaw " + std::to_string(yaw_deg);
    if (tilted) title += " tilt " + std::to_string(tilt_deg);
    pngs[o] = bundle::files::heatmap(o, yaw_deg, tilted, tilt_deg);
    drawHeatmap(dir / pngs[o], base, p, vps, s.s.data() + o * plane, vmax, title);
  });
  return pngs;
}

}  // namespace vantage
