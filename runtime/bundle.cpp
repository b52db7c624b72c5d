#include "vantage/runtime/bundle.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

/// manifest.json's coverage ceiling, NaN when it has none (baked before it was recorded).
double ceilingOf(const bundle::Manifest& m) {
  const auto j = nlohmann::json::parse(m.coverage_json, nullptr, false);
  if (!j.is_object() || !j.contains("ceiling") || !j["ceiling"].is_number())
    return std::numeric_limits<double>::quiet_NaN();
  const double c = j["ceiling"].get<double>();
  return c >= 0 && c <= 1 ? c : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Bundle Bundle::load(const fs::path& dir, const BundleLoadOptions& opt) {
  namespace f = bundle::files;
  const std::string fix = "; re-run vantage bake to make it";
  const bundle::Manifest m = bundle::readManifest(dir);
  if (opt.verify_hashes) {
    const auto damaged = bundle::damagedFiles(dir, m);
    if (!damaged.empty())
      throw Error(dir.string() + ": bundle is damaged (" + damaged.front() + " since the bake)" +
                  fix);
  }
  if (!opt.expected_map.empty() && sha256File(opt.expected_map) != m.provenance.map.sha256)
    throw Error(dir.string() + ": bundle was baked for another map (" + m.provenance.map.path +
                ", not " + opt.expected_map.string() + "); re-run vantage bake on " +
                opt.expected_map.string());
  Bundle b;
  b.dir = dir;
  b.manifest = m;
  const auto& grid = m.sizes.viewpoint_grid;
  b.grid_width = grid.width;
  b.grid_height = grid.height;
  b.stride_m = grid.cell_m;
  b.origin_x_m = grid.origin_x_m;
  b.origin_y_m = grid.origin_y_m;
  b.resolution_m = m.map_resolution_m;
  b.total_area_m2 = m.sizes.total_area_m2;
  b.orientations = static_cast<int>(m.sizes.orientations);
  const NpyArray vp = readNpy(dir / f::kViewpoints);
  if (vp.dtype != "<f4" || vp.shape.size() != 2 || vp.shape[1] < 3 ||
      vp.shape[0] != m.sizes.viewpoints)
    throw Error(dir.string() + ": " + f::kViewpoints + " does not hold the manifest's " +
                std::to_string(m.sizes.viewpoints) + " viewpoints" + fix);
  const float* v = vp.as<float>();
  const int64_t cols = vp.shape[1];
  for (int o = 0; o < b.orientations; ++o) {
    b.yaw_rad.push_back(v[o * cols + 2]);
    b.tilt_rad.push_back(cols >= 4 ? v[o * cols + 3] : 0.0);
  }
  b.position_of_cell.assign(static_cast<size_t>(b.grid_width) * b.grid_height, -1);
  for (int64_t row = 0; row < vp.shape[0]; row += b.orientations) {
    const std::array<float, 2> p{v[row * cols], v[row * cols + 1]};
    const int32_t cell = b.cellAt(p[0], p[1]);
    if (cell < 0) throw Error(dir.string() + ": a viewpoint lies off the viewpoint grid" + fix);
    b.position_of_cell[cell] = static_cast<int32_t>(b.positions.size());
    b.cell_of_position.push_back(cell);
    b.positions.push_back(p);
  }
  b.targets = MappedNpy(dir / f::kTargets, "<f4");
  b.v_indptr = MappedNpy(dir / f::kVIndptr, "<i8");
  b.v_indices = MappedNpy(dir / f::kVIndices, "<i4");
  b.vt_indptr = MappedNpy(dir / f::kVtIndptr, "<i8");
  b.vt_indices = MappedNpy(dir / f::kVtIndices, "<i4");
  if (b.targets.shape().size() != 2 || b.targets.shape()[1] != 4 || b.cells() != m.sizes.targets ||
      b.v_indptr.count() != b.viewpoints() + 1 || b.vt_indptr.count() != b.cells() + 1 ||
      b.v_indptr.as<int64_t>()[b.viewpoints()] != b.v_indices.count() ||
      b.vt_indices.count() != b.v_indices.count())
    throw Error(dir.string() + ": visibility arrays do not match the viewpoints and cells" + fix);
  b.potential = readMapServerYaml(dir / f::kPotentialYaml);
  const auto& pm = m.sizes.potential_map;
  if (b.potential.width != pm.width || b.potential.height != pm.height ||
      std::abs(b.potential.resolution_m - pm.cell_m) > 1e-9 ||
      std::abs(b.potential.origin_x_m - pm.origin_x_m) > 1e-6 ||
      std::abs(b.potential.origin_y_m - pm.origin_y_m) > 1e-6)
    throw Error(dir.string() + ": potential.yaml/.pgm does not match the manifest's potential map" +
                fix);
  b.coverage_ceiling_ = ceilingOf(b.manifest);
  return b;
}

int32_t Bundle::cellAt(double x, double y) const {
  const auto u = static_cast<int32_t>(std::floor((x - origin_x_m) / stride_m));
  const auto w = static_cast<int32_t>(std::floor((y - origin_y_m) / stride_m));
  if (u < 0 || w < 0 || u >= grid_width || w >= grid_height) return -1;
  return w * grid_width + u;
}

size_t Bundle::mappedBytes() const {
  return static_cast<size_t>(targets.count()) * 4 + static_cast<size_t>(v_indptr.count()) * 8 +
         static_cast<size_t>(v_indices.count()) * 4 + static_cast<size_t>(vt_indptr.count()) * 8 +
         static_cast<size_t>(vt_indices.count()) * 4;
}

Eigen::Isometry3d Bundle::cameraPose(int64_t viewpoint) const {
  const int64_t p = viewpoint / orientations;
  const int o = static_cast<int>(viewpoint % orientations);
  return manifest.camera.cameraInMap(Pose2{positions[p][0], positions[p][1], yaw_rad[o]},
                                     tilt_rad[o] * 180.0 / M_PI);
}

void Bundle::checkViewpoint(int64_t viewpoint) const {
  if (viewpoint < 0 || viewpoint >= viewpoints())
    throw Error("viewpoint " + std::to_string(viewpoint) + " is not in the bundle (0 to " +
                std::to_string(viewpoints() - 1) + ")");
}

}  // namespace vantage
