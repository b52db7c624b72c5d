// The potential location map (paper Fig. 3), the viewpoint grid, and the strength tensors (Fig. 4).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vantage/error.h"
#include "vantage/precompute/bake.h"

namespace vantage {

bool BakeOptions::isValid(std::string* error) const {
  std::ostringstream e;
  const auto& c = camera;
  if (!(c.width_px > 0 && c.height_px > 0))
    e << "camera width_px and height_px must be > 0 (a zero field of view sees nothing)";
  else if (!(c.fx_px > 0 && c.fy_px > 0 && std::isfinite(c.fx_px) && std::isfinite(c.fy_px)))
    e << "camera fx_px and fy_px must be finite and > 0";
  else if (!(c.min_range_m >= 0 && c.min_range_m < c.max_range_m))
    e << "camera min_range_m (" << c.min_range_m << ") must be >= 0 and below max_range_m ("
      << c.max_range_m << ")";
  else if (!(yaws >= 1 && orientations() <= 64))
    e << "yaws must be >= 1 (and yaws × tilts <= 64), got " << yaws;
  else if (tilts_deg.empty())
    e << "tilts_deg needs at least one value (0 for none)";
  else if (!(viewpoint_stride_m > 0))
    e << "viewpoint_stride_m must be > 0";
  else if (!(robot_radius_m >= 0 && robot_radius_m < 2))
    e << "robot_radius_m must be in [0, 2) m";
  else if (!(camera_height_m > 0 && camera_height_m < 3))
    e << "camera_height_m must be in (0, 3) m";
  else if (!(std::abs(camera_pitch_down_deg) < 90))
    e << "camera_pitch_down_deg must be in (-90, 90)";
  else if (!(obstacle_min_height_m < obstacle_max_height_m))
    e << "obstacle_min_height_m must be below obstacle_max_height_m";
  else if (backend != "embree" && backend != "embree-pixel" && backend != "reference" &&
           backend != "cpu-dda" && backend != "cuda")
    e << "unknown backend '" << backend << "' (use embree, embree-pixel, cpu-dda, cuda or reference)";
  else if (!(device_memory_mb >= 0))
    e << "device_memory_mb must be >= 0 (0: automatic)";
  else if (!(min_incidence_deg >= 0 && min_incidence_deg < 90))
    e << "min_incidence_deg must be in [0, 90)";
  else if (!(pixel_step >= 1))
    e << "pixel_step must be >= 1";
  if (error) *error = e.str();
  return e.str().empty();
}

double detectFloorHeight(const VoxelMap& map) {
  const auto& g = map.grid();
  std::vector<int64_t> count(static_cast<size_t>(g.size[2]), 0);
  for (int32_t j = 0; j < g.size[1]; ++j)
    for (int32_t i = 0; i < g.size[0]; ++i)
      for (int32_t k = 0; k + 1 < g.size[2]; ++k)
        if (map.occupied(g.index(i, j, k))) {
          while (k + 1 < g.size[2] && map.occupied(g.index(i, j, k + 1))) ++k;  // top of the run
          if (k + 1 < g.size[2] && map.free(g.index(i, j, k + 1))) ++count[k];
          break;
        }
  const auto best = std::max_element(count.begin(), count.end()) - count.begin();
  if (count[best] == 0) throw Error("the map has no horizontal surface to take as the floor");
  return g.origin_m[2] + (best + 1) * g.resolution_m;
}

PotentialMap buildPotentialMap(const VoxelMap& map, const ContainerResult& containers,
                               const BakeOptions& opt) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  PotentialMap p;
  p.width = g.size[0];
  p.height = g.size[1];
  p.resolution_m = r;
  p.origin_x_m = g.origin_m[0];
  p.origin_y_m = g.origin_m[1];
  const size_t n = static_cast<size_t>(p.width) * p.height;
  p.cells.assign(n, PotentialMap::Cell::kUnknown);
  p.labels.assign(n, 0);
  const int32_t k0 = std::max(0, g.cellOf(2, opt.floor() + opt.obstacle_min_height_m));
  const int32_t k1 = std::min(g.size[2] - 1, g.cellOf(2, opt.floor() + opt.obstacle_max_height_m));
  for (int32_t j = 0; j < p.height; ++j)
    for (int32_t i = 0; i < p.width; ++i) {
      int occ = 0, fre = 0;
      for (int32_t k = k0; k <= k1; ++k) {
        const int64_t idx = g.index(i, j, k);
        occ += map.occupied(idx);
        fre += map.free(idx);
      }
      // Occupied: anything in the robot's height band. Free: no obstacle and most of the band
      // seen free. Otherwise unknown.
      auto& c = p.cells[p.at(i, j)];
      if (occ > 0)
        c = PotentialMap::Cell::kOccupied;
      else if (k1 >= k0 && 2 * fre >= (k1 - k0 + 1))
        c = PotentialMap::Cell::kFree;
    }
  for (size_t t = 0; t < containers.targets.points.size(); ++t) {
    const auto& pt = containers.targets.points[t];
    const int32_t i = g.cellOf(0, pt[0]), j = g.cellOf(1, pt[1]);
    if (i < 0 || j < 0 || i >= p.width || j >= p.height) continue;
    p.cells[p.at(i, j)] = PotentialMap::Cell::kContainer;
    p.labels[p.at(i, j)] = containers.targets.container[t];
  }
  // Navigable: free, and no occupied, container or unknown cell within the robot radius.
  p.navigable.assign(n, 0);
  for (size_t c = 0; c < n; ++c) p.navigable[c] = p.cells[c] == PotentialMap::Cell::kFree;
  const int rad = static_cast<int>(std::ceil(opt.robot_radius_m / r));
  std::vector<std::pair<int, int>> disk;
  for (int dj = -rad; dj <= rad; ++dj)
    for (int di = -rad; di <= rad; ++di)
      if (std::hypot(di * r, dj * r) <= opt.robot_radius_m + 1e-9) disk.emplace_back(di, dj);
  std::vector<uint8_t> nav = p.navigable;
  for (int32_t j = 0; j < p.height; ++j)
    for (int32_t i = 0; i < p.width; ++i) {
      if (p.cells[p.at(i, j)] == PotentialMap::Cell::kFree) continue;
      for (auto [di, dj] : disk) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < p.width && b < p.height) nav[p.at(a, b)] = 0;
      }
    }
  p.navigable = std::move(nav);
  return p;
}

Viewpoints makeViewpoints(const PotentialMap& p, const BakeOptions& opt) {
  const double r = p.resolution_m;
  const double f = opt.viewpoint_stride_m / r;
  if (std::abs(f - std::round(f)) > 1e-6 || std::round(f) < 1)
    throw Error("viewpoint_stride_m (" + std::to_string(opt.viewpoint_stride_m) +
                ") must be a whole multiple of the map resolution (" + std::to_string(r) +
                "); pass e.g. --viewpoint-stride " + std::to_string(std::max(1.0, std::round(f)) * r));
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

Strengths computeStrengths(const Visibility& vis, const Viewpoints& vps, double cell_area_m2,
                           double total_area_m2) {
  Strengths s;
  s.orientations = vps.orientations();
  s.width = vps.grid_width;
  s.height = vps.grid_height;
  const size_t plane = static_cast<size_t>(s.width) * s.height;
  s.s.assign(plane * s.orientations, std::numeric_limits<float>::quiet_NaN());
  s.fused.assign(plane, std::numeric_limits<float>::quiet_NaN());
  for (size_t p = 0; p < vps.positions.size(); ++p) {
    const size_t cell = static_cast<size_t>(vps.cell[p]);
    float best = 0;
    for (int o = 0; o < s.orientations; ++o) {
      const int64_t row = static_cast<int64_t>(p) * s.orientations + o;
      const double seen = static_cast<double>(vis.indptr[row + 1] - vis.indptr[row]);
      const float value = static_cast<float>(seen * cell_area_m2 / total_area_m2);
      s.s[o * plane + cell] = value;
      best = std::max(best, value);
    }
    s.fused[cell] = best;
  }
  return s;
}

}  // namespace vantage
