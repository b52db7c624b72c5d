#include "vantage/densebake/problem_io.h"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/npy.h"

namespace vantage::densebake {

namespace fs = std::filesystem;

bool isProblemFolder(const fs::path& dir) {
  std::ifstream f(dir / "problem.txt");
  std::string format, name;
  return f >> format >> name && format == "format" && name == "vantage-dense-problem";
}

namespace {

void writeProblemFiles(const fs::path& tmp, const Problem& p, const CsrPattern& expected,
                       const std::string& provenance) {
  {
    std::ofstream f(tmp / "problem.txt");
    f << std::setprecision(17);
    f << "format vantage-dense-problem 1\n";
    f << "grid_origin_m " << p.grid.origin_m[0] << " " << p.grid.origin_m[1] << " "
      << p.grid.origin_m[2] << "\n";
    f << "grid_resolution_m " << p.grid.resolution_m << "\n";
    f << "grid_size " << p.grid.size[0] << " " << p.grid.size[1] << " " << p.grid.size[2] << "\n";
    f << "unknown_occludes " << (p.unknown_occludes ? 1 : 0) << "\n";
    const auto& c = p.camera;
    f << "camera " << c.width_px << " " << c.height_px << " " << c.fx_px << " " << c.fy_px << " "
      << c.cx_px << " " << c.cy_px << " " << c.min_range_m << " " << c.max_range_m << "\n";
    f << "sin_incidence " << p.sin_incidence << "\n";
    f << "target_epsilon_m " << p.target_epsilon_m << "\n";
    std::istringstream lines(provenance);
    for (std::string line; std::getline(lines, line);) f << "# " << line << "\n";
    if (!f) throw Error(tmp.string() + "/problem.txt: write failed");
  }
  std::vector<double> axes;
  for (const auto& a : p.axes)
    for (const double* v : {a.right, a.down, a.forward}) axes.insert(axes.end(), v, v + 3);
  std::vector<int64_t> boxes;
  std::vector<float> boxes_xy;
  for (const auto& b : p.boxes) {
    boxes.insert(boxes.end(), {b.first, b.count});
    boxes_xy.insert(boxes_xy.end(), {b.min_x, b.min_y, b.max_x, b.max_y});
  }
  const auto n = [](size_t s) { return static_cast<int64_t>(s); };
  writeNpy(tmp / "occupied.npy", {n(p.occupied.size())}, p.occupied);
  writeNpy(tmp / "unknown.npy", {n(p.unknown.size())}, p.unknown);
  writeNpy(tmp / "axes.npy", {n(p.axes.size()), 9}, axes);
  writeNpy(tmp / "cameras.npy", "<f4", {n(p.cameras.size()), 3}, p.cameras.data(), 4);
  writeNpy(tmp / "targets.npy", "<f4", {n(p.targets.size()), 3}, p.targets.data(), 4);
  writeNpy(tmp / "boxes.npy", {n(p.boxes.size()), 2}, boxes);
  writeNpy(tmp / "boxes_xy.npy", {n(p.boxes.size()), 4}, boxes_xy);
  writeNpy(tmp / "expected_indptr.npy", {n(expected.indptr.size())}, expected.indptr);
  writeNpy(tmp / "expected_indices.npy", {n(expected.indices.size())}, expected.indices);
}

}  // namespace

void writeProblem(const fs::path& dir, const Problem& p, const CsrPattern& expected,
                  const std::string& provenance, bool overwrite) {
  const std::string why = p.check();
  if (!why.empty()) throw Error("export: inconsistent problem: " + why);
  AtomicOutputs out(overwrite);
  out.folder(
      dir, [&](const fs::path& tmp) { writeProblemFiles(tmp, p, expected, provenance); },
      [](const fs::path& existing) { return isProblemFolder(existing); });
  out.commit();
}

namespace {

template <typename T>
std::vector<T> load(const fs::path& path, const char* dtype, int64_t columns, int64_t* rows) {
  const NpyArray a = readNpy(path);
  if (a.dtype != dtype || (columns > 0 && (a.shape.size() != 2 || a.shape[1] != columns)) ||
      (columns == 0 && a.shape.size() != 1))
    throw Error(path.string() + ": expected " + dtype +
                (columns ? " [N, " + std::to_string(columns) + "]" : " [N]") + ", got " + a.dtype +
                " with " + std::to_string(a.shape.size()) + " dimensions");
  if (rows) *rows = a.shape[0];
  std::vector<T> v(static_cast<size_t>(a.count()));
  std::copy(a.as<T>(), a.as<T>() + v.size(), v.begin());
  return v;
}

}  // namespace

namespace {

/// problem.txt: its format line, then one key and its numbers a line.
std::map<std::string, std::vector<double>> readKeyValues(const fs::path& dir) {
  std::ifstream f(dir / "problem.txt");
  if (!f)
    throw Error((dir / "problem.txt").string() + ": missing; this is not a dense problem export");
  std::map<std::string, std::vector<double>> kv;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "format") {
      std::string name;
      int version = 0;
      s >> name >> version;
      if (name != "vantage-dense-problem" || version != 1)
        throw Error((dir / "problem.txt").string() + ": not a version 1 vantage dense problem");
      continue;
    }
    for (double x; s >> x;) kv[key].push_back(x);
  }
  return kv;
}

/// The grids' words, the orientations' axes, the cameras, targets and boxes.
void readArrays(const fs::path& dir, Problem* pp) {
  Problem& p = *pp;
  p.occupied = load<uint64_t>(dir / "occupied.npy", "<u8", 0, nullptr);
  p.unknown = load<uint64_t>(dir / "unknown.npy", "<u8", 0, nullptr);
  int64_t rows = 0;
  const auto axes = load<double>(dir / "axes.npy", "<f8", 9, &rows);
  for (int64_t r = 0; r < rows; ++r) {
    kernels::CameraAxes a;
    for (int i = 0; i < 3; ++i) {
      a.right[i] = axes[r * 9 + i];
      a.down[i] = axes[r * 9 + 3 + i];
      a.forward[i] = axes[r * 9 + 6 + i];
    }
    p.axes.push_back(a);
  }
  const auto cams = load<float>(dir / "cameras.npy", "<f4", 3, &rows);
  for (int64_t r = 0; r < rows; ++r)
    p.cameras.push_back({cams[r * 3], cams[r * 3 + 1], cams[r * 3 + 2]});
  const auto tg = load<float>(dir / "targets.npy", "<f4", 3, &rows);
  for (int64_t r = 0; r < rows; ++r) p.targets.push_back({tg[r * 3], tg[r * 3 + 1], tg[r * 3 + 2]});
  const auto boxes = load<int64_t>(dir / "boxes.npy", "<i8", 2, &rows);
  int64_t xy_rows = 0;
  const auto xy = load<float>(dir / "boxes_xy.npy", "<f4", 4, &xy_rows);
  if (xy_rows != rows) throw Error((dir / "boxes_xy.npy").string() + ": one row per box expected");
  for (int64_t r = 0; r < rows; ++r)
    p.boxes.push_back(
        {boxes[r * 2], boxes[r * 2 + 1], xy[r * 4], xy[r * 4 + 1], xy[r * 4 + 2], xy[r * 4 + 3]});
}

}  // namespace

Problem readProblem(const fs::path& dir, CsrPattern* expected) {
  const std::map<std::string, std::vector<double>> kv = readKeyValues(dir);
  auto get = [&](const std::string& key, size_t count) {
    auto it = kv.find(key);
    if (it == kv.end() || it->second.size() != count)
      throw Error((dir / "problem.txt").string() + ": '" + key + "' needs " +
                  std::to_string(count) + " values");
    return it->second;
  };
  Problem p;
  const auto o = get("grid_origin_m", 3), s = get("grid_size", 3), c = get("camera", 8);
  for (int a = 0; a < 3; ++a) {
    p.grid.origin_m[a] = o[a];
    p.grid.size[a] = static_cast<int32_t>(s[a]);
  }
  p.grid.resolution_m = get("grid_resolution_m", 1)[0];
  p.unknown_occludes = get("unknown_occludes", 1)[0] != 0;
  p.camera.width_px = static_cast<int32_t>(c[0]);
  p.camera.height_px = static_cast<int32_t>(c[1]);
  p.camera.fx_px = c[2];
  p.camera.fy_px = c[3];
  p.camera.cx_px = c[4];
  p.camera.cy_px = c[5];
  p.camera.min_range_m = c[6];
  p.camera.max_range_m = c[7];
  p.sin_incidence = get("sin_incidence", 1)[0];
  p.target_epsilon_m = get("target_epsilon_m", 1)[0];
  readArrays(dir, &p);
  const std::string why = p.check();
  if (!why.empty()) throw Error(dir.string() + ": inconsistent problem: " + why);
  if (expected) {
    expected->indptr = load<int64_t>(dir / "expected_indptr.npy", "<i8", 0, nullptr);
    expected->indices = load<int32_t>(dir / "expected_indices.npy", "<i4", 0, nullptr);
    expected->rows = static_cast<int64_t>(expected->indptr.size()) - 1;
    expected->cols = static_cast<int64_t>(p.targets.size());
    if (expected->rows != static_cast<int64_t>(p.cameras.size()) * p.orientations())
      throw Error((dir / "expected_indptr.npy").string() +
                  ": row count does not match cameras × orientations");
  }
  return p;
}

}  // namespace vantage::densebake
