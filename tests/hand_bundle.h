#pragma once
// A bundle written by hand, file by file as the bake writes it (the runtime reads only files):
// for tests of the search against hand-computed answers and of what the reader refuses.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "vantage/core/bundle_format.h"
#include "vantage/core/hash.h"
#include "vantage/core/image.h"
#include "vantage/core/map_server.h"
#include "vantage/core/npy.h"
#include "vantage/core/sparse.h"

namespace vantage::test {

namespace fs = std::filesystem;

/// A hand-made bundle: a W × H viewpoint grid (stride 1 m) with blocked cells, one orientation
/// (yaw 0) unless told, the given rows of V over `cells` container cells (map resolution 0.05 m).
struct HandBundle {
  int W, H, O = 1;
  std::vector<std::string> rows;  ///< grid, top row first: '.' navigable, '#' blocked
  int64_t cells = 0;
  std::vector<std::vector<int32_t>> v = {};  ///< per viewpoint (position-major), the cells it sees
  /// Target rows (x, y, z, container id), one per cell; when empty, cell c lies alone at
  /// (100 + c, 100) on container 1.
  std::vector<std::array<float, 4>> targets = {};
  /// When set, O = yaws × tilts: orientation o has yaw 2π (o / T) / (O / T), tilt tilts[o % T].
  std::vector<double> tilts_deg = {};
  /// The class of each container (id − 1); "table" for those not named.
  std::vector<std::string> classes = {};

  fs::path write(const fs::path& dir) const {
    fs::create_directories(dir);
    std::vector<float> vp, tg;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (rows[H - 1 - y][x] != '.') continue;
        const int T = tilts_deg.empty() ? 1 : static_cast<int>(tilts_deg.size());
        for (int o = 0; o < O; ++o) {
          vp.push_back(x + 0.5f);
          vp.push_back(y + 0.5f);
          vp.push_back(static_cast<float>(2 * M_PI * (o / T) / (O / T)));
          if (!tilts_deg.empty()) vp.push_back(static_cast<float>(tilts_deg[o % T] * M_PI / 180));
        }
      }
    for (int64_t c = 0; c < cells; ++c) {
      if (targets.empty())
        tg.insert(tg.end(), {100.0f + c, 100.0f, 0.75f, 1.0f});
      else
        tg.insert(tg.end(), targets.at(c).begin(), targets.at(c).end());
    }
    const int cols = tilts_deg.empty() ? 3 : 4;
    const int64_t n = static_cast<int64_t>(vp.size() / cols);
    CsrPattern V;
    V.rows = n;
    V.cols = cells;
    V.indptr.push_back(0);
    for (int64_t r = 0; r < n; ++r) {
      if (r < static_cast<int64_t>(v.size())) {
        std::set<int32_t> sorted(v[r].begin(), v[r].end());  // as the bake writes rows
        V.indices.insert(V.indices.end(), sorted.begin(), sorted.end());
      }
      V.indptr.push_back(static_cast<int64_t>(V.indices.size()));
    }
    const CsrPattern Vt = transposePattern(V);
    writeNpy(dir / "viewpoints.npy", {n, cols}, vp);
    writeNpy(dir / "targets.npy", {cells, 4}, tg);
    using Named = std::pair<const CsrPattern*, const char*>;
    for (const auto& [a, name] : {Named{&V, "visibility"}, Named{&Vt, "visibility_t"}}) {
      const PackedPattern p = packPattern(*a);
      writeNpy(dir / (std::string(name) + "_offsets.npy"), {a->rows + 1}, p.offsets);
      writeNpy(dir / (std::string(name) + "_rows.npy"), {static_cast<int64_t>(p.bytes.size())},
               p.bytes);
    }
    writeMapServerPair(dir / "potential.yaml", "potential.pgm", W, H,
                       std::vector<uint8_t>(W * H, 254), 1.0, 0, 0);
    // The manifest through the format module, as the bake writes it.
    bundle::Manifest m;
    m.provenance.map = {"hand", "x"};
    m.map_resolution_m = 0.05;
    // The 3D map's grid holds every target, and the containers their ids (the reader checks).
    std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};
    int64_t containers = 1;
    for (int64_t c = 0; c < cells; ++c)
      for (int a = 0; a < 4; ++a) {
        const float t = tg[4 * c + a];
        if (a == 3) {
          containers = std::max<int64_t>(containers, static_cast<int64_t>(t));  // ids from 1
          continue;
        }
        lo[a] = std::min<double>(lo[a], std::floor(t));
        hi[a] = std::max<double>(hi[a], std::ceil(t) + 1);
      }
    m.map_grid_origin_m = lo;
    for (int a = 0; a < 3; ++a)
      m.map_grid_size[a] = static_cast<int32_t>(std::ceil((hi[a] - lo[a]) / m.map_resolution_m));
    m.sizes.containers = containers;
    // Every other file of a bundle: the strengths V gives (paper Fig. 4, NaN off the viewpoints),
    // the container list, the labels picture.
    const size_t plane = static_cast<size_t>(W) * H;
    std::vector<float> strength(plane * O, NAN), fused(plane, NAN);
    for (int64_t r = 0; r < n; r += O) {
      const auto x = static_cast<size_t>(vp[static_cast<size_t>(r * cols)]);
      const auto y = static_cast<size_t>(vp[static_cast<size_t>(r * cols + 1)]);
      const size_t cell = y * W + x;
      float best = 0;
      for (int o = 0; o < O; ++o) {
        const auto seen = static_cast<double>(V.indptr[r + o + 1] - V.indptr[r + o]);
        const auto value = static_cast<float>(cells ? seen * 0.0025 / (cells * 0.0025) : 0.0);
        strength[o * plane + cell] = value;
        best = std::max(best, value);
      }
      fused[cell] = best;
    }
    writeNpy(dir / "strength.npy", {O, H, W}, strength);
    writeNpy(dir / "strength_fused.npy", {H, W}, fused);
    writeGrayPng(dir / "labels.png", W, H, std::vector<uint16_t>(static_cast<size_t>(W * H)), true);
    nlohmann::json list = nlohmann::json::array();
    for (int64_t id = 1; id <= containers; ++id) {
      int64_t first = -1, count = 0;
      double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the outline: the cells' bounding box
      std::vector<double> tops;               // the height: the cells' (upper) median top
      for (int64_t c = 0; c < cells; ++c)
        if (static_cast<int64_t>(tg[4 * c + 3]) == id) {
          const double x = tg[4 * c], y = tg[4 * c + 1];
          if (first < 0) first = c, x0 = x1 = x, y0 = y1 = y;
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          tops.push_back(static_cast<double>(tg[4 * c + 2]) - m.floor_height_m);
          ++count;
        }
      std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(tops.size() / 2),
                       tops.end());
      const double e = 0.025;
      list.push_back(
          {{"id", id},
           {"name", "container_" + std::to_string(id)},
           {"class", static_cast<size_t>(id) <= classes.size()
                         ? classes[static_cast<size_t>(id - 1)]
                         : std::string("table")},
           {"area_m2", count * 0.0025},
           {"height_m", tops.empty() ? 0.75 : tops[tops.size() / 2]},
           {"outline_m", {{x0 - e, y0 - e}, {x1 + e, y0 - e}, {x1 + e, y1 + e}, {x0 - e, y1 + e}}},
           {"cells", count},
           {"first_target", std::max<int64_t>(first, 0)}});
    }
    std::ofstream(dir / "containers.json")
        << nlohmann::json{{"total_area_m2", cells * 0.0025}, {"containers", list}}.dump(2);
    m.options_json =
        R"({"camera":{"width_px":640,"height_px":480,"fx_px":525.0,"fy_px":525.0,
        "cx_px":319.5,"cy_px":239.5,"min_range_m":0.5,"max_range_m":4.0},
        "camera_height_m":1.0,"camera_pitch_down_deg":20.0,"tilts_deg":)" +
        nlohmann::json(tilts_deg.empty() ? std::vector<double>{0.0} : tilts_deg).dump() +
        ",\"yaws\":" + std::to_string(O / std::max<int>(1, tilts_deg.size())) + "}";
    m.sizes.positions = n / O;
    m.sizes.orientations = O;
    m.sizes.viewpoints = n;
    m.sizes.targets = cells;
    m.sizes.visibility_nnz = V.nnz();
    m.sizes.total_area_m2 = cells * 0.0025;
    m.sizes.viewpoint_grid = {W, H, 1.0, 0.0, 0.0};
    m.sizes.potential_map = {W, H, 1.0, 0.0, 0.0};
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename() != bundle::files::kManifest)
        m.files_sha256[e.path().filename().string()] = sha256File(e.path());
    std::ofstream(dir / bundle::files::kManifest) << bundle::toJson(m);
    return dir;
  }
};

}  // namespace vantage::test
