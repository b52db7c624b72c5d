#include "vantage/runtime/bundle.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/memory.h"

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

using Fail = std::function<void(const std::string& file, const std::string& what)>;

/// Every container cell finite, inside the 3D map's grid, on a container the manifest counts
/// (ids 1 to sizes.containers).
void validateTargets(const Bundle& b, const Fail& fail) {
  const auto& m = b.manifest;
  const float* t = b.targets.as<float>();
  const double slack = 2 * m.map_resolution_m;
  for (int64_t c = 0; c < b.cells(); ++c) {
    const float* r = t + 4 * c;
    for (int a = 0; a < 3; ++a) {
      const double lo = m.map_grid_origin_m[a] - slack;
      const double hi = lo + m.map_grid_size[a] * m.map_resolution_m + 2 * slack;
      if (!(r[a] >= lo && r[a] <= hi))
        fail(bundle::files::kTargets, "cell " + std::to_string(c) + " lies outside the map");
    }
    // Container ids count from 1 (0 is "no container" in labels.png and containers.json).
    if (!(r[3] >= 1 && r[3] <= static_cast<double>(m.sizes.containers) &&
          r[3] == std::floor(r[3]))) {
      std::ostringstream id;
      id << r[3];
      fail(bundle::files::kTargets, "cell " + std::to_string(c) + " names container " + id.str() +
                                        ", not one of the manifest's " +
                                        std::to_string(m.sizes.containers));
    }
  }
}

/// One packed pattern read from a file (sparse.h's checkPacked); its entry count.
int64_t validatePacked(const MappedNpy& offsets, const MappedNpy& rows, int64_t n_rows,
                       int64_t cols, const char* offsets_file, const char* rows_file,
                       const Fail& fail) {
  if (offsets.shape().size() != 1 || offsets.count() != n_rows + 1)
    fail(offsets_file, "does not hold " + std::to_string(n_rows + 1) + " row offsets");
  if (rows.shape().size() != 1) fail(rows_file, "is not one-dimensional");
  int64_t nnz = 0;
  const std::string problem = checkPacked(n_rows, cols, offsets.as<int64_t>(), offsets.count(),
                                          rows.as<uint8_t>(), rows.count(), &nnz);
  if (!problem.empty())
    fail(rows_file, "is not packed rows of " + std::to_string(cols) + " columns (" + problem + ")");
  return nnz;
}

/// V (viewpoints × cells) and Vᵀ (cells × viewpoints) well formed, of the manifest's size, and
/// each the transpose of the other (one pass: V's rows in order meet each Vᵀ row in order, read
/// through one cursor per Vᵀ row).
void validateVisibility(const Bundle& b, const Fail& fail) {
  namespace f = bundle::files;
  const int64_t nnz = validatePacked(b.v_offsets, b.v_rows, b.viewpoints(), b.cells(), f::kVOffsets,
                                     f::kVRows, fail);
  const int64_t nnz_t = validatePacked(b.vt_offsets, b.vt_rows, b.cells(), b.viewpoints(),
                                       f::kVtOffsets, f::kVtRows, fail);
  if (nnz != b.manifest.sizes.visibility_nnz || nnz_t != nnz)
    fail(f::kVRows, "and " + std::string(f::kVtRows) + " do not hold the manifest's " +
                        std::to_string(b.manifest.sizes.visibility_nnz) + " pairs");
  const PackedRows v = b.visibility();
  struct Cursor {
    const uint8_t* p;
    int64_t left;  ///< entries of the row not yet read
    int64_t last;  ///< the last viewpoint read
  };
  std::vector<Cursor> next(static_cast<size_t>(b.cells()));
  const int64_t* tp = b.vt_offsets.as<int64_t>();
  for (int64_t c = 0; c < b.cells(); ++c) {
    next[c].p = b.vt_rows.as<uint8_t>() + tp[c];
    next[c].left = PackedRows::readVarint(next[c].p);
    next[c].last = -1;
  }
  for (int64_t vp = 0; vp < b.viewpoints(); ++vp)
    v.forEach(vp, [&](int32_t c) {
      Cursor& k = next[c];
      if (k.left == 0 || (k.last += PackedRows::readVarint(k.p) + 1) != vp)
        fail(f::kVtRows, "is not the transpose of " + std::string(f::kVRows) + " (viewpoint " +
                             std::to_string(vp) + ", cell " + std::to_string(c) + ")");
      --k.left;
    });
}

}  // namespace

namespace {

/// viewpoints.npy: the manifest's count, finite, each position's orientations in order, every
/// position on its own cell of the viewpoint grid; fills the yaws, tilts and position tables.
void readViewpoints(Bundle* bp, const Fail& fail) {
  namespace f = bundle::files;
  Bundle& b = *bp;
  const fs::path& dir = b.dir;
  const bundle::Manifest& m = b.manifest;
  const NpyArray vp = readNpy(dir / f::kViewpoints);
  if (vp.dtype != "<f4" || vp.shape.size() != 2 || vp.shape[1] < 3 || vp.shape[1] > 4 ||
      vp.shape[0] != m.sizes.viewpoints)
    fail(f::kViewpoints, "does not hold the manifest's " + std::to_string(m.sizes.viewpoints) +
                             " viewpoints (float32, 3 or 4 columns)");
  const double grid_cells = static_cast<double>(b.grid_width) * b.grid_height;
  checkMemory(grid_cells * (sizeof(int32_t) + 1),
              "the bundle's viewpoint grid (" + std::to_string(b.grid_width) + " × " +
                  std::to_string(b.grid_height) + " cells, manifest.json)",
              "is it a real bundle? re-run vantage bake to make it");
  const float* v = vp.as<float>();
  const int64_t cols = vp.shape[1];
  for (int64_t row = 0; row < vp.shape[0] * cols; ++row)
    if (!std::isfinite(v[row])) fail(f::kViewpoints, "holds a NaN or infinite value");
  // Orientation o is yaw 2π (o / T) / yaws and tilt tilts_deg[o % T], as the bake makes them.
  const auto T = static_cast<int>(m.camera.tilts_deg.size());
  if (T > 1 && cols < 4) fail(f::kViewpoints, "has no tilt column, though the bake had tilts");
  for (int o = 0; o < b.orientations && o < vp.shape[0]; ++o) {
    const double yaw = 2 * M_PI * (o / T) / m.yaws;
    const double tilt = cols >= 4 ? m.camera.tilts_deg[static_cast<size_t>(o % T)] * M_PI / 180 : 0;
    if (std::abs(v[o * cols + 2] - yaw) > 1e-5 ||
        (cols >= 4 && std::abs(v[o * cols + 3] - tilt) > 1e-5))
      fail(f::kViewpoints, "orientation " + std::to_string(o) +
                               " is not the manifest's (yaw 2πk/options.yaws, options.tilts_deg)");
    b.yaw_rad.push_back(v[o * cols + 2]);
    b.tilt_rad.push_back(cols >= 4 ? v[o * cols + 3] : 0.0);
  }
  b.position_of_cell.assign(static_cast<size_t>(grid_cells), -1);
  for (int64_t row = 0; row < vp.shape[0]; row += b.orientations) {
    const std::array<float, 2> p{v[row * cols], v[row * cols + 1]};
    for (int o = 0; o < b.orientations; ++o) {
      const float* r = v + (row + o) * cols;
      if (r[0] != p[0] || r[1] != p[1] || r[2] != v[o * cols + 2] ||
          (cols >= 4 && r[3] != v[o * cols + 3]))
        fail(f::kViewpoints, "row " + std::to_string(row + o) +
                                 " breaks the layout (each position's orientations in order)");
    }
    const int32_t cell = b.cellAt(p[0], p[1]);
    if (cell < 0) fail(f::kViewpoints, "holds a viewpoint off the viewpoint grid");
    if (b.position_of_cell[cell] >= 0) fail(f::kViewpoints, "holds two positions in one grid cell");
    // At its cell's centre, cells in row-major order (as the bake walks the grid).
    const double cx = b.origin_x_m + (cell % b.grid_width + 0.5) * b.stride_m;
    const double cy = b.origin_y_m + (cell / b.grid_width + 0.5) * b.stride_m;
    if (std::abs(p[0] - cx) > 1e-3 * b.stride_m + 1e-5 * std::abs(cx) ||
        std::abs(p[1] - cy) > 1e-3 * b.stride_m + 1e-5 * std::abs(cy))
      fail(f::kViewpoints, "row " + std::to_string(row) + " is not at its grid cell's centre");
    if (!b.cell_of_position.empty() && cell < b.cell_of_position.back())
      fail(f::kViewpoints, "row " + std::to_string(row) +
                               " breaks the order (positions in the grid's row-major order)");
    b.position_of_cell[cell] = static_cast<int32_t>(b.positions.size());
    b.cell_of_position.push_back(cell);
    b.positions.push_back(p);
  }
}

/// The strength tensors (read by Python and the ROS node) must have the viewpoint grid's shape.
/// Checked before anything grid-sized is allocated: the files' lengths (checked against their
/// shapes by MappedNpy) vouch for the manifest's grid.
void validateStrengthShapes(const Bundle& b, const Fail& fail) {
  namespace f = bundle::files;
  const fs::path& dir = b.dir;
  const MappedNpy strength(dir / f::kStrength, "<f4");
  const MappedNpy fused(dir / f::kStrengthFused, "<f4");
  if (strength.shape() != std::vector<int64_t>{b.orientations, b.grid_height, b.grid_width})
    fail(f::kStrength, "is not orientations × grid height × grid width (float32)");
  if (fused.shape() != std::vector<int64_t>{b.grid_height, b.grid_width})
    fail(f::kStrengthFused, "is not grid height × grid width (float32)");
}

/// The strengths are what V gives (paper Fig. 4): at each viewpoint its cells' area over the
/// total container area, in [0, 1]; the fused map the largest over orientations; NaN off the
/// viewpoints.
void validateStrengthValues(const Bundle& b, const Fail& fail) {
  namespace f = bundle::files;
  const MappedNpy strength(b.dir / f::kStrength, "<f4");
  const MappedNpy fused(b.dir / f::kStrengthFused, "<f4");
  const float* s = strength.as<float>();
  const float* fu = fused.as<float>();
  const size_t plane = static_cast<size_t>(b.grid_width) * b.grid_height;
  const double cell_m2 = b.resolution_m * b.resolution_m;
  std::vector<bool> on(plane, false);
  const PackedRows v = b.visibility();
  for (size_t p = 0; p < b.positions.size(); ++p) {
    const auto cell = static_cast<size_t>(b.cell_of_position[p]);
    on[cell] = true;
    float best = 0;
    for (int o = 0; o < b.orientations; ++o) {
      const int64_t vp = static_cast<int64_t>(p) * b.orientations + o;
      const double want = b.total_area_m2 > 0 ? v.count(vp) * cell_m2 / b.total_area_m2 : 0.0;
      const float got = s[o * plane + cell];
      if (!(got >= 0 && got <= 1 && std::abs(got - want) <= 1e-5 * std::max(1.0, want)))
        fail(f::kStrength, "at viewpoint " + std::to_string(vp) +
                               " is not what V gives (its cells' area over the total)");
      best = std::max(best, got);
    }
    if (!(fu[cell] == best))
      fail(f::kStrengthFused, "is not the largest strength over orientations");
  }
  for (size_t cell = 0; cell < plane; ++cell) {
    if (on[cell]) continue;
    bool nan = std::isnan(fu[cell]);
    for (int o = 0; o < b.orientations && nan; ++o) nan = std::isnan(s[o * plane + cell]);
    if (!nan) fail(f::kStrength, "holds a value where the grid has no viewpoint");
  }
}

/// Every position on a free cell of the potential map (the bake places them on navigable ones).
void validatePositionsFree(const Bundle& b, const Fail& fail) {
  const OccupancyGrid2D& g = b.potential;
  for (size_t p = 0; p < b.positions.size(); ++p) {
    const double fx = std::floor((b.positions[p][0] - g.origin_x_m) / g.resolution_m);
    const double fy = std::floor((b.positions[p][1] - g.origin_y_m) / g.resolution_m);
    if (!(fx >= 0 && fy >= 0 && fx < g.width && fy < g.height) ||
        g.at(static_cast<int>(fx), static_cast<int>(fy)) != OccupancyGrid2D::Cell::kFree)
      fail(bundle::files::kViewpoints,
           "holds position " + std::to_string(p) + " on no free cell of the potential map");
  }
}

}  // namespace

void Bundle::readBack(const fs::path& staged) { (void)load(staged); }

Bundle Bundle::load(const fs::path& dir, const BundleLoadOptions& opt) {
  namespace f = bundle::files;
  const std::string fix = "; re-run vantage bake to make it";
  const bundle::Manifest m = bundle::readManifest(dir);
  if (opt.verify_hashes) {
    const auto damaged = bundle::damagedFiles(dir, m);
    if (!damaged.empty())
      throw Error(dir.string() + ": bundle is damaged since the bake (" + damaged.front() + ")" +
                  fix);
  }
  bundle::checkDerived(dir, m);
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
  const auto fail = [&](const std::string& file, const std::string& what) {
    throw Error(dir.string() + ": " + file + " " + what + fix);
  };
  validateStrengthShapes(b, fail);  // the files vouch for the grid before it is allocated
  readViewpoints(&b, fail);
  b.targets = MappedNpy(dir / f::kTargets, "<f4");
  b.v_offsets = MappedNpy(dir / f::kVOffsets, "<i8");
  b.v_rows = MappedNpy(dir / f::kVRows, "|u1");
  b.vt_offsets = MappedNpy(dir / f::kVtOffsets, "<i8");
  b.vt_rows = MappedNpy(dir / f::kVtRows, "|u1");
  if (b.targets.shape().size() != 2 || b.targets.shape()[1] != 4 || b.cells() != m.sizes.targets)
    fail(f::kTargets, "does not hold the manifest's " + std::to_string(m.sizes.targets) +
                          " container cells (float32, 4 columns)");
  validateTargets(b, fail);
  validateVisibility(b, fail);
  b.container_class = bundle::checkContainers(dir, m, b.targets.as<float>());
  try {
    b.potential = readMapServerYaml(dir / f::kPotentialYaml, f::kPotentialPgm);
  } catch (const Error& e) {
    throw Error(e.what() + fix);
  }
  const auto& pm = m.sizes.potential_map;
  if (b.potential.width != pm.width || b.potential.height != pm.height ||
      std::abs(b.potential.resolution_m - pm.cell_m) > 1e-9 ||
      std::abs(b.potential.origin_x_m - pm.origin_x_m) > 1e-6 ||
      std::abs(b.potential.origin_y_m - pm.origin_y_m) > 1e-6)
    throw Error(dir.string() + ": potential.yaml/.pgm does not match the manifest's potential map" +
                fix);
  validatePositionsFree(b, fail);
  validateStrengthValues(b, fail);
  b.coverage_ceiling_ = ceilingOf(b.manifest);
  return b;
}

int32_t Bundle::cellAt(double x, double y) const {
  const double fu = std::floor((x - origin_x_m) / stride_m);
  const double fw = std::floor((y - origin_y_m) / stride_m);
  // Compared as doubles first: NaN and far-off points never reach the integer casts.
  if (!(fu >= 0 && fw >= 0 && fu < grid_width && fw < grid_height)) return -1;
  const auto u = static_cast<int32_t>(fu);
  const auto w = static_cast<int32_t>(fw);
  return w * grid_width + u;
}

size_t Bundle::mappedBytes() const {
  return static_cast<size_t>(targets.count()) * 4 + static_cast<size_t>(v_offsets.count()) * 8 +
         static_cast<size_t>(v_rows.count()) + static_cast<size_t>(vt_offsets.count()) * 8 +
         static_cast<size_t>(vt_rows.count());
}

Eigen::Isometry3d Bundle::cameraPose(int64_t viewpoint) const {
  return manifest.camera.cameraInMap(viewPose(viewpoint), viewTilt(viewpoint) * 180.0 / M_PI);
}

void Bundle::checkViewpoint(int64_t viewpoint) const {
  if (viewpoint < 0 || viewpoint >= viewpoints())
    throw Error("viewpoint " + std::to_string(viewpoint) + " is not in the bundle (0 to " +
                std::to_string(viewpoints() - 1) + ")");
}

}  // namespace vantage
