// The bake driver and the bundle writer.
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "vantage/atomic_file.h"
#include "vantage/error.h"
#include "vantage/hash.h"
#include "vantage/npy.h"
#include "vantage/occupancy_grid.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/image.h"

namespace vantage {

namespace fs = std::filesystem;

BakeResult bake(const VoxelMap& map, const Semantics& sem, const BakeOptions& options,
                const ProgressFn& progress) {
  BakeOptions opt = options;
  if (std::isnan(opt.floor_height_m)) opt.floor_height_m = detectFloorHeight(map);
  std::string why;
  if (!opt.isValid(&why)) throw Error("invalid bake options: " + why);
  if (opt.expected_resolution_m > 0 &&
      std::abs(opt.expected_resolution_m - map.grid().resolution_m) > 1e-9)
    throw Error("the map's resolution is " + std::to_string(map.grid().resolution_m) +
                " m but the config expects " + std::to_string(opt.expected_resolution_m) +
                " m; re-map at that resolution or change bake.resolution_m");
  auto report = [&](std::string_view phase, double f) {
    if (progress) progress(phase, f);
  };
  BakeResult r;
  r.floor_height_m = opt.floor_height_m;
  auto t0 = std::chrono::steady_clock::now();
  auto lap = [&](const char* phase) {
    const auto now = std::chrono::steady_clock::now();
    r.seconds[phase] = std::chrono::duration<double>(now - t0).count();
    t0 = now;
  };
  report("containers", 0);
  r.containers = extractContainers(map, sem, opt);
  lap("containers");
  report("potential map", 0);
  r.potential = buildPotentialMap(map, r.containers, opt);
  lap("potential_map");
  r.viewpoints = makeViewpoints(r.potential, opt);
  lap("viewpoints");
  r.visibility = computeVisibility(map, r.containers.targets, r.viewpoints, opt,
                                   &r.visibility_stats, nullptr, true, progress);
  lap("visibility");
  CsrPattern v;
  v.rows = r.visibility.rows();
  v.cols = static_cast<int64_t>(r.containers.targets.points.size());
  v.indptr = r.visibility.indptr;
  v.indices = r.visibility.indices;
  r.visibility_t = transposePattern(v);
  lap("transpose");
  const double cell = map.grid().resolution_m * map.grid().resolution_m;
  r.strengths = computeStrengths(r.visibility, r.viewpoints, cell, r.containers.total_area_m2);
  lap("strengths");
  return r;
}

namespace {

/// The potential location map as an RGB picture, `scale` pixels per cell, y up.
Image potentialImage(const PotentialMap& p, int scale) {
  Image img(p.width * scale, p.height * scale);
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i) {
      Rgb c{205, 205, 205};
      switch (p.cells[p.at(i, j)]) {
        case PotentialMap::Cell::kFree: c = {255, 255, 255}; break;
        case PotentialMap::Cell::kOccupied: c = {40, 40, 40}; break;
        case PotentialMap::Cell::kContainer: c = {40, 170, 60}; break;
        default: break;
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

/// One heatmap: strengths over the potential map, a colour bar (0 .. vmax) and a title.
void writeHeatmap(const fs::path& path, const PotentialMap& p, const Viewpoints& vps,
                  const float* values, float vmax, const std::string& title) {
  const int scale = std::max(1, std::min(8, 900 / std::max(1, p.width)));
  const Image base = potentialImage(p, scale);
  const int bar_w = 120, top = 40;
  Image img(base.width() + bar_w, base.height() + top + 10);
  for (int y = 0; y < base.height(); ++y)
    for (int x = 0; x < base.width(); ++x) img.set(x, y + top, base.get(x, y));
  const double px_per_m = scale / p.resolution_m;
  const int cell_px = std::max(1, static_cast<int>(std::lround(vps.stride_m * px_per_m)));
  for (size_t q = 0; q < vps.positions.size(); ++q) {
    const float v = values[vps.cell[q]];
    if (!std::isfinite(v)) continue;  // no viewpoint here; 0 is drawn (navigable, sees nothing)
    const int x = static_cast<int>(std::lround((vps.positions[q][0] - p.origin_x_m - vps.stride_m / 2) * px_per_m));
    const int y = base.height() -
                  static_cast<int>(std::lround((vps.positions[q][1] - p.origin_y_m + vps.stride_m / 2) * px_per_m));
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

template <typename T>
std::vector<T> flatten(const std::vector<std::array<T, 3>>& v) {
  std::vector<T> out;
  for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

}  // namespace

void writeBundle(const fs::path& dir, const BakeResult& r, const BakeOptions& opt,
                 const nlohmann::json& manifest_in, bool overwrite) {
  std::error_code ec;
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  if (fs::exists(dir, ec) && !overwrite)
    throw Error(dir.string() + ": already exists; pass --force to replace the bundle");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(dir.string() + ": exists and is not a bundle folder");
  if (!fs::is_directory(parent, ec))
    throw Error(dir.string() + ": output folder '" + parent.string() + "' does not exist");
  const fs::path tmp = temporarySibling(dir);
  try {
    if (!fs::create_directory(tmp, ec) || ec)
      throw Error(dir.string() + ": cannot create a folder in '" + parent.string() + "' (" +
                  (ec ? ec.message() : std::string("exists")) + "); is it writable?");
    const auto& p = r.potential;
    const auto& vps = r.viewpoints;
    // Potential location map, map_server pair: free 254, occupied 0, unknown 205, container 50
    // (map_server reads containers as occupied: the robot cannot drive through a table).
    std::vector<uint8_t> px(p.cells.size());
    for (size_t c = 0; c < px.size(); ++c) {
      static const uint8_t value[4] = {205, 254, 0, 50};
      px[c] = value[static_cast<int>(p.cells[c])];
    }
    writeMapServerPair(tmp / "potential.yaml", "potential.pgm", p.width, p.height, px, p.resolution_m,
                       p.origin_x_m, p.origin_y_m);
    std::vector<uint16_t> labels(p.labels.size());
    for (int j = 0; j < p.height; ++j)  // image rows top down, like the PGM
      for (int i = 0; i < p.width; ++i)
        labels[static_cast<size_t>(p.height - 1 - j) * p.width + i] = static_cast<uint16_t>(p.labels[p.at(i, j)]);
    writeGrayPng(tmp / "labels.png", p.width, p.height, labels, true);

    nlohmann::json cj = nlohmann::json::array();
    for (const auto& c : r.containers.containers)
      cj.push_back({{"id", c.id}, {"name", c.name}, {"class", c.cls}, {"hand_given", c.hand_given},
                    {"area_m2", c.area_m2}, {"height_m", c.height_m}, {"cells", c.target_count},
                    {"first_target", c.first_target}, {"outline_m", c.outline}});
    {
      std::ofstream f(tmp / "containers.json");
      f << nlohmann::json{{"total_area_m2", r.containers.total_area_m2}, {"containers", cj}}.dump(2) << "\n";
    }
    // Viewpoints: x, y, yaw (+ tilt when tilts are used), position-major, orientation-minor.
    const bool tilted = opt.tilts_deg.size() > 1 || opt.tilts_deg[0] != 0.0;
    const int cols = tilted ? 4 : 3;
    std::vector<float> vp;
    vp.reserve(static_cast<size_t>(vps.count()) * cols);
    for (const auto& pos : vps.positions)
      for (int o = 0; o < vps.orientations(); ++o) {
        vp.push_back(pos[0]);
        vp.push_back(pos[1]);
        vp.push_back(static_cast<float>(vps.yaw_rad[o]));
        if (tilted) vp.push_back(static_cast<float>(vps.tilt_rad[o]));
      }
    writeNpy(tmp / "viewpoints.npy", {vps.count(), cols}, vp);
    const auto& t = r.containers.targets;
    std::vector<float> tg;
    for (size_t n = 0; n < t.points.size(); ++n) {
      tg.insert(tg.end(), t.points[n].begin(), t.points[n].end());
      tg.push_back(static_cast<float>(t.container[n]));
    }
    writeNpy(tmp / "targets.npy", {static_cast<int64_t>(t.points.size()), 4}, tg);
    const auto& s = r.strengths;
    writeNpy(tmp / "strength.npy", {s.orientations, s.height, s.width}, s.s);
    writeNpy(tmp / "strength_fused.npy", {s.height, s.width}, s.fused);
    writeNpy(tmp / "visibility_indptr.npy", {static_cast<int64_t>(r.visibility.indptr.size())}, r.visibility.indptr);
    writeNpy(tmp / "visibility_indices.npy", {static_cast<int64_t>(r.visibility.indices.size())}, r.visibility.indices);
    writeNpy(tmp / "visibility_t_indptr.npy", {static_cast<int64_t>(r.visibility_t.indptr.size())}, r.visibility_t.indptr);
    writeNpy(tmp / "visibility_t_indices.npy", {static_cast<int64_t>(r.visibility_t.indices.size())}, r.visibility_t.indices);

    // Heatmaps on one colour scale (the fused maximum), as in the paper's Fig. 4.
    float vmax = 0;
    for (float v : s.fused)
      if (std::isfinite(v)) vmax = std::max(vmax, v);
    const size_t plane = static_cast<size_t>(s.width) * s.height;
    std::vector<std::string> pngs;
    for (int o = 0; o < s.orientations; ++o) {
      std::ostringstream name, title;
      const int yaw_deg = static_cast<int>(std::lround(vps.yaw_rad[o] * 180 / M_PI));
      name << "heatmap_o" << std::setw(2) << std::setfill('0') << o << "_yaw" << std::setw(3) << yaw_deg;
      title << "yaw " << yaw_deg;
      if (tilted) {
        const int tilt = static_cast<int>(std::lround(vps.tilt_rad[o] * 180 / M_PI));
        name << "_tilt" << tilt;
        title << " tilt " << tilt;
      }
      name << ".png";
      writeHeatmap(tmp / name.str(), p, vps, s.s.data() + o * plane, vmax, title.str());
      pngs.push_back(name.str());
    }
    writeHeatmap(tmp / "heatmap_fused.png", p, vps, s.fused.data(), vmax,
                 "best of " + std::to_string(s.orientations) + " orientations");
    pngs.push_back("heatmap_fused.png");

    nlohmann::json m = manifest_in;
    m["format"] = "vantage-bundle";
    m["format_version"] = 1;
    m["sizes"] = {{"positions", vps.positions.size()}, {"orientations", vps.orientations()},
                  {"viewpoints", vps.count()}, {"targets", t.points.size()},
                  {"containers", r.containers.containers.size()},
                  {"visibility_nnz", r.visibility.nnz()},
                  {"total_area_m2", r.containers.total_area_m2},
                  {"viewpoint_grid", {{"width", vps.grid_width}, {"height", vps.grid_height},
                                      {"stride_m", vps.stride_m}, {"origin_m", {vps.origin_x_m, vps.origin_y_m}}}},
                  {"potential_map", {{"width", p.width}, {"height", p.height}, {"resolution_m", p.resolution_m},
                                     {"origin_m", {p.origin_x_m, p.origin_y_m}}}}};
    m["timings_s"] = r.seconds;
    m["floor_height_m"] = r.floor_height_m;
    m["visibility_stats"] = {{"backend", opt.backend}, {"device", r.visibility_stats.device},
                             {"tiles", r.visibility_stats.tiles}, {"rays", r.visibility_stats.rays},
                             {"pairs_in_range", r.visibility_stats.pairs_tested},
                             {"seconds", r.visibility_stats.seconds},
                             {"rays_per_s", r.visibility_stats.seconds > 0 ? r.visibility_stats.rays / r.visibility_stats.seconds : 0.0}};
    m["heatmaps"] = pngs;
    nlohmann::json files;
    for (const auto& e : fs::directory_iterator(tmp))
      files[e.path().filename().string()] = sha256File(e.path());
    m["files_sha256"] = files;
    {
      std::ofstream f(tmp / "manifest.json");
      f << m.dump(2) << "\n";
      if (!f) throw Error(dir.string() + ": manifest could not be written");
    }
    if (fs::exists(dir, ec)) {
      const fs::path old = temporarySibling(dir);
      fs::rename(dir, old);
      fs::rename(tmp, dir);
      fs::remove_all(old, ec);
    } else {
      fs::rename(tmp, dir);
    }
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw Error(dir.string() + ": bundle could not be written: " + e.code().message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace vantage
