#include "vantage/runtime/bundle.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/error.h"
#include "vantage/hash.h"

namespace vantage {

namespace fs = std::filesystem;

Bundle Bundle::load(const fs::path& dir, const BundleLoadOptions& opt) {
  std::error_code ec;
  const std::string fix = "; re-run vantage bake to make it";
  if (!fs::is_directory(dir, ec)) throw Error(dir.string() + ": bundle folder does not exist" + fix);
  std::ifstream in(dir / "manifest.json");
  if (!in) throw Error(dir.string() + ": not a bake bundle (no manifest.json)" + fix);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json m = nlohmann::json::parse(text.str(), nullptr, false);
  if (m.is_discarded() || m.value("format", "") != "vantage-bundle")
    throw Error(dir.string() + ": manifest.json is not a vantage bundle manifest" + fix);
  if (m.value("format_version", 0) != 1)
    throw Error(dir.string() + ": bundle format version " + std::to_string(m.value("format_version", 0)) +
                ", this vantage reads version 1; re-run vantage bake with this version");
  for (const char* key : {"sizes", "map", "files_sha256"})
    if (!m.contains(key)) throw Error(dir.string() + ": manifest.json lacks '" + key + "'" + fix);
  if (opt.verify_hashes)
    for (const auto& [name, hash] : m["files_sha256"].items()) {
      if (!fs::exists(dir / name, ec)) throw Error(dir.string() + ": bundle file " + name + " is missing" + fix);
      if (sha256File(dir / name) != hash.get<std::string>())
        throw Error(dir.string() + ": bundle file " + name + " was modified since the bake" + fix);
    }
  if (!opt.expected_map.empty()) {
    const std::string h = sha256File(opt.expected_map);
    if (h != m["map"].value("sha256", ""))
      throw Error(dir.string() + ": bundle was baked for another map (" + m["map"].value("path", "?") +
                  ", not " + opt.expected_map.string() + "); re-run vantage bake on " +
                  opt.expected_map.string());
  }
  Bundle b;
  b.dir = dir;
  b.manifest_text = text.str();
  const auto& sz = m["sizes"];
  const auto& grid = sz["viewpoint_grid"];
  b.grid_width = grid["width"];
  b.grid_height = grid["height"];
  b.stride_m = grid["stride_m"];
  b.origin_x_m = grid["origin_m"][0];
  b.origin_y_m = grid["origin_m"][1];
  b.resolution_m = m["map"]["resolution_m"];
  b.total_area_m2 = sz["total_area_m2"];
  b.orientations = sz["orientations"];
  const NpyArray vp = readNpy(dir / "viewpoints.npy");
  if (vp.dtype != "<f4" || vp.shape.size() != 2 || vp.shape[1] < 3 || b.orientations < 1 ||
      vp.shape[0] % b.orientations != 0)
    throw Error(dir.string() + ": viewpoints.npy has an unexpected shape" + fix);
  const float* v = vp.as<float>();
  const int64_t cols = vp.shape[1];
  for (int o = 0; o < b.orientations; ++o) b.yaw_rad.push_back(v[o * cols + 2]);
  b.position_of_cell.assign(static_cast<size_t>(b.grid_width) * b.grid_height, -1);
  for (int64_t row = 0; row < vp.shape[0]; row += b.orientations) {
    const std::array<float, 2> p{v[row * cols], v[row * cols + 1]};
    const int32_t cell = b.cellAt(p[0], p[1]);
    if (cell < 0) throw Error(dir.string() + ": a viewpoint lies off the viewpoint grid" + fix);
    b.position_of_cell[cell] = static_cast<int32_t>(b.positions.size());
    b.cell_of_position.push_back(cell);
    b.positions.push_back(p);
  }
  b.targets = MappedNpy(dir / "targets.npy", "<f4");
  b.v_indptr = MappedNpy(dir / "visibility_indptr.npy", "<i8");
  b.v_indices = MappedNpy(dir / "visibility_indices.npy", "<i4");
  b.vt_indptr = MappedNpy(dir / "visibility_t_indptr.npy", "<i8");
  b.vt_indices = MappedNpy(dir / "visibility_t_indices.npy", "<i4");
  if (b.v_indptr.count() != b.viewpoints() + 1 || b.vt_indptr.count() != b.cells() + 1 ||
      b.v_indptr.as<int64_t>()[b.viewpoints()] != b.v_indices.count() ||
      b.vt_indices.count() != b.v_indices.count())
    throw Error(dir.string() + ": visibility arrays do not match the viewpoints and cells" + fix);
  b.potential = readMapServerYaml(dir / "potential.yaml");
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

}  // namespace vantage
