// The viewpoint grid: navigable positions every viewpoint_stride_m, times K yaws and the tilts.
#include "vantage/precompute/viewpoints.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "vantage/core/error.h"

namespace vantage {

Viewpoints makeViewpoints(const PotentialMap& p, const BakeOptions& opt) {
  const double r = p.resolution_m;
  const double f = opt.viewpoint_stride_m / r;
  if (std::abs(f - std::round(f)) > 1e-6 || std::round(f) < 1)
    throw Error("viewpoint_stride_m (" + std::to_string(opt.viewpoint_stride_m) +
                    ") must be a whole multiple of the map resolution (" + std::to_string(r) +
                    "); set viewpoint_stride_m to e.g. " +
                    std::to_string(std::max(1.0, std::round(f)) * r),
                {"viewpoint_stride_m"});
  Viewpoints v;
  v.stride_m = opt.viewpoint_stride_m;
  v.origin_x_m = p.origin_x_m;
  v.origin_y_m = p.origin_y_m;
  const int factor = static_cast<int>(std::lround(f));
  v.grid_width = (p.width + factor - 1) / factor;
  v.grid_height = (p.height + factor - 1) / factor;
  for (int y = 0; y < v.grid_height; ++y)
    for (int x = 0; x < v.grid_width; ++x) {
      const double cx = v.origin_x_m + (x + 0.5) * v.stride_m;
      const double cy = v.origin_y_m + (y + 0.5) * v.stride_m;
      const int i = static_cast<int>(std::floor((cx - p.origin_x_m) / r));
      const int j = static_cast<int>(std::floor((cy - p.origin_y_m) / r));
      if (i < 0 || j < 0 || i >= p.width || j >= p.height || !p.navigable[p.at(i, j)]) continue;
      v.positions.push_back({static_cast<float>(cx), static_cast<float>(cy)});
      v.cell.push_back(y * v.grid_width + x);
    }
  for (int k = 0; k < opt.yaws; ++k)
    for (double tilt : opt.tilts_deg) {
      v.yaw_rad.push_back(2 * M_PI * k / opt.yaws);
      v.tilt_rad.push_back(tilt * M_PI / 180.0);
    }
  if (v.positions.empty())
    throw Error("no navigable viewpoint: no free cell is farther than robot_radius_m (" +
                std::to_string(opt.robot_radius_m) +
                " m) from obstacles and unknown space; check the map and the obstacle band");
  return v;
}

}  // namespace vantage
