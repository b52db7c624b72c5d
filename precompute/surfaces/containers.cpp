// Container surfaces from a 3D map (paper §3): horizontal top faces in a class's height band with
// free space above, grown under small standing objects, grouped, and filtered by area.
#include "vantage/precompute/containers.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <queue>
#include <set>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"

namespace vantage {

namespace {

struct Cell {
  int32_t i, j, k;
};

std::string fmt(double v, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// The map with the voxel rules for container surfaces; heights are measured from the floor.
struct SurfaceMap {
  const VoxelMap& map;
  const kernels::GridGeometry& g;
  double r;        ///< voxel edge (m)
  int nx, ny, nz;  ///< grid size
  int clear;       ///< clearance above a surface (voxels)
  int obj_max;     ///< tallest object that may stand on a surface (voxels)
  double floor_m;  ///< floor height (m, map frame)

  /// Height above the floor of the top face of layer k.
  double topOf(int32_t k) const { return g.origin_m[2] + (k + 1) * r - floor_m; }
  int64_t idx(int32_t i, int32_t j, int32_t k) const { return g.index(i, j, k); }
  /// Occupied, and inside the grid's height.
  bool occupied(int32_t i, int32_t j, int32_t k) const {
    return k >= 0 && k < nz && map.occupied(idx(i, j, k));
  }
  /// Seen free, or above the grid.
  bool isFree(int32_t i, int32_t j, int32_t k) const {
    return k >= nz || (k >= 0 && map.free(idx(i, j, k)));
  }
  /// A bare surface: free right above, nothing occupied within the clearance.
  bool bare(int32_t i, int32_t j, int32_t k) const {
    if (!occupied(i, j, k) || !isFree(i, j, k + 1)) return false;
    for (int d = 2; d <= clear; ++d)
      if (occupied(i, j, k + d)) return false;
    return true;
  }
  /// A surface under a small object: an occupied run of at most obj_max voxels, then free.
  bool underObject(int32_t i, int32_t j, int32_t k) const {
    if (!occupied(i, j, k) || !occupied(i, j, k + 1)) return false;
    int d = 1;
    while (d <= obj_max && occupied(i, j, k + d)) ++d;
    if (d > obj_max || !isFree(i, j, k + d)) return false;
    return true;
  }
};

/// Which classes count: those of the searched object, or all.
/// @throws Error when the searched object is not in the semantics.
std::set<std::string> activeClasses(const Semantics& sem, const BakeOptions& opt) {
  std::set<std::string> active;
  if (!opt.object.empty()) {
    auto it = sem.objects.find(opt.object);
    if (it == sem.objects.end()) {
      std::string list;
      for (const auto& [o, _] : sem.objects) list += (list.empty() ? "" : ", ") + o;
      throw Error("unknown object '" + opt.object + "' (semantics lists: " + list + ")");
    }
    active.insert(it->second.begin(), it->second.end());
  } else {
    for (const auto& c : sem.classes) active.insert(c.name);
  }
  return active;
}

/// The map and surface rules for a semantics: voxel counts of its clearance and object height.
SurfaceMap surfaceMap(const VoxelMap& map, const Semantics& sem, const BakeOptions& opt) {
  const auto& g = map.grid();
  const double r = g.resolution_m;
  const int nx = g.size[0], ny = g.size[1], nz = g.size[2];
  const int clear = std::max(1, static_cast<int>(std::lround(sem.clearance_m / r)));
  const int obj_max = static_cast<int>(std::floor(sem.max_object_height_m / r + 1e-9));
  // Heights are measured from the floor; points stay in the map frame.
  const double floor_m = opt.floor();
  return {map, g, r, nx, ny, nz, clear, obj_max, floor_m};
}

/// Bare top faces whose height lies in any class's band, k-major then j, then i.
std::vector<Cell> bareCandidates(const SurfaceMap& s, const Semantics& sem) {
  double band_lo = 1e9, band_hi = -1e9;
  for (const auto& c : sem.classes) {
    band_lo = std::min(band_lo, c.min_height_m);
    band_hi = std::max(band_hi, c.max_height_m);
  }
  std::vector<Cell> candidates;
  for (int32_t k = 0; k < s.nz; ++k) {
    const double top = s.topOf(k);
    if (top < band_lo - 1e-6 || top > band_hi + 1e-6) continue;
    for (int32_t j = 0; j < s.ny; ++j)
      for (int32_t i = 0; i < s.nx; ++i)
        if (s.bare(i, j, k)) candidates.push_back({i, j, k});
  }
  return candidates;
}

/// Whether voxel (a, b, z), a step dk in height from a component's cell, joins the component:
/// inside the grid, in no component yet, and a bare surface or (same level) one under an object.
bool joinsComponent(const SurfaceMap& s, const std::vector<int32_t>& comp, int32_t a, int32_t b,
                    int32_t z, int dk) {
  if (a < 0 || b < 0 || a >= s.nx || b >= s.ny || z < 0 || z >= s.nz) return false;
  if (comp[s.idx(a, b, z)] >= 0) return false;
  // Growing under objects keeps the level of the surface it starts from.
  return s.bare(a, b, z) || (dk == 0 && s.underObject(a, b, z));
}

/// The candidates grouped into components (breadth first from each ungrouped candidate), grown
/// under standing objects at the level of the surface they grow from.
std::vector<std::vector<Cell>> growGroups(const SurfaceMap& s,
                                          const std::vector<Cell>& candidates) {
  std::vector<int32_t> comp(static_cast<size_t>(s.g.voxelCount()), -1);
  std::vector<std::vector<Cell>> groups;
  for (const Cell& c0 : candidates) {
    if (comp[s.idx(c0.i, c0.j, c0.k)] >= 0) continue;
    const auto id = static_cast<int32_t>(groups.size());
    groups.emplace_back();
    std::queue<Cell> q;
    q.push(c0);
    comp[s.idx(c0.i, c0.j, c0.k)] = id;
    while (!q.empty()) {
      const Cell c = q.front();
      q.pop();
      groups[id].push_back(c);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          for (int dk = -1; dk <= 1; ++dk) {
            if (!di && !dj) continue;
            const int32_t a = c.i + di, b = c.j + dj, z = c.k + dk;
            if (joinsComponent(s, comp, a, b, z, dk)) {
              comp[s.idx(a, b, z)] = id;
              q.push({a, b, z});
            }
          }
    }
  }
  return groups;
}

/// Columns already claimed by a hand-given container.
bool inHand(const Semantics& sem, double x, double y) {
  for (const auto& h : sem.hand_containers)
    if (insidePolygon(h.polygon, x, y)) return true;
  return false;
}

/// Appends container c with its cells (top-face centres pts, VoxelMap indices voxels) to out:
/// numbers and names it, records its targets, outline (unless given) and area.
void addContainer(ContainerResult* out, double r, Container c,
                  const std::vector<std::array<double, 3>>& pts,
                  const std::vector<int64_t>& voxels) {
  c.id = static_cast<int>(out->containers.size()) + 1;
  if (c.name.empty()) c.name = c.cls + "_" + std::to_string(c.id);
  c.first_target = static_cast<int64_t>(out->targets.points.size());
  c.target_count = static_cast<int64_t>(pts.size());
  std::vector<std::array<double, 2>> corners;
  for (size_t n = 0; n < pts.size(); ++n) {
    out->targets.points.push_back({static_cast<float>(pts[n][0]), static_cast<float>(pts[n][1]),
                                   static_cast<float>(pts[n][2])});
    out->targets.container.push_back(c.id);
    out->targets.voxel.push_back(voxels[n]);
    for (int cx = -1; cx <= 1; cx += 2)
      for (int cy = -1; cy <= 1; cy += 2)
        corners.push_back({pts[n][0] + cx * r / 2, pts[n][1] + cy * r / 2});
  }
  if (c.outline.empty()) c.outline = convexHull(corners);
  c.area_m2 = static_cast<double>(pts.size()) * r * r;
  out->total_area_m2 += c.area_m2;
  out->containers.push_back(std::move(c));
}

/// A group's surface cells: the highest per column, without columns inside a hand container.
std::vector<Cell> topCells(const SurfaceMap& s, const Semantics& sem, std::vector<Cell>& cells) {
  // One cell per column: the highest. A surface two voxels thick, or a one-voxel object on it,
  // also matches the under-object rule one level down; the top face is what a camera sees.
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return std::tie(a.j, a.i, b.k) < std::tie(b.j, b.i, a.k);
  });
  std::vector<Cell> kept;
  for (const Cell& c : cells) {
    if (!kept.empty() && kept.back().i == c.i && kept.back().j == c.j) continue;
    if (!inHand(sem, s.g.centreOf(0, c.i), s.g.centreOf(1, c.j))) kept.push_back(c);
  }
  return kept;
}

/// The first class whose height band and area range fit and that is searched; else null, with
/// the last rule that failed in *reason (left empty when no band fits).
const ContainerClass* matchClass(const Semantics& sem, const std::set<std::string>& active,
                                 const BakeOptions& opt, double height, double area,
                                 std::string* reason) {
  for (const auto& cls : sem.classes) {
    if (height < cls.min_height_m - 1e-6 || height > cls.max_height_m + 1e-6) continue;
    if (area < cls.min_area_m2) {
      *reason = "area below " + cls.name + " minimum " + fmt(cls.min_area_m2) + " m²";
      continue;
    }
    if (area > cls.max_area_m2) {
      *reason = "area above " + cls.name + " maximum " + fmt(cls.max_area_m2) + " m²";
      continue;
    }
    if (!active.count(cls.name)) {
      *reason = "class " + cls.name + " is not searched for object '" + opt.object + "'";
      continue;
    }
    return &cls;
  }
  return nullptr;
}

/// Classifies each group by its median top height and area: a container of the matching class
/// into out, or a rejected surface (with the reason) into out->rejected.
void classifyGroups(const SurfaceMap& s, const Semantics& sem, const std::set<std::string>& active,
                    const BakeOptions& opt, std::vector<std::vector<Cell>>& groups,
                    ContainerResult* out) {
  const double r = s.r;
  for (auto& cells : groups) {
    std::vector<Cell> kept = topCells(s, sem, cells);
    if (kept.empty()) continue;
    std::vector<double> tops;
    for (const Cell& c : kept) tops.push_back(s.topOf(c.k));
    std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
    const double height = tops[tops.size() / 2];
    const double area = static_cast<double>(kept.size()) * r * r;
    std::string reason;
    const ContainerClass* match = matchClass(sem, active, opt, height, area, &reason);
    if (!match) {
      if (reason.empty()) reason = "height outside every class band";
      out->rejected.push_back({height, area, reason});
      continue;
    }
    Container c;
    c.cls = match->name;
    c.height_m = height;
    std::sort(kept.begin(), kept.end(),
              [](const Cell& a, const Cell& b) { return std::tie(a.j, a.i) < std::tie(b.j, b.i); });
    std::vector<std::array<double, 3>> pts;
    std::vector<int64_t> vox;
    for (const Cell& cell : kept) {
      pts.push_back(
          {s.g.centreOf(0, cell.i), s.g.centreOf(1, cell.j), s.topOf(cell.k) + s.floor_m});
      vox.push_back(s.idx(cell.i, cell.j, cell.k));
    }
    addContainer(out, r, std::move(c), pts, vox);
  }
}

/// Adds the searched hand-given containers: every column centre inside the polygon, at the
/// given height. @throws Error for one that covers no map cell.
void addHandContainers(const SurfaceMap& s, const Semantics& sem,
                       const std::set<std::string>& active, ContainerResult* out) {
  const auto& g = s.g;
  const double r = s.r;
  const double floor_m = s.floor_m;
  for (const auto& h : sem.hand_containers) {
    if (!active.count(h.cls)) continue;
    std::vector<std::array<double, 3>> pts;
    std::vector<int64_t> vox;
    const int32_t k = std::clamp(g.cellOf(2, floor_m + h.height_m - r / 2), 0, s.nz - 1);
    for (int32_t j = 0; j < s.ny; ++j)
      for (int32_t i = 0; i < s.nx; ++i)
        if (insidePolygon(h.polygon, g.centreOf(0, i), g.centreOf(1, j))) {
          pts.push_back({g.centreOf(0, i), g.centreOf(1, j), floor_m + h.height_m});
          vox.push_back(s.idx(i, j, k));
        }
    if (pts.empty()) throw Error("hand container '" + h.name + "' covers no map cell");
    Container c;
    c.cls = h.cls;
    c.name = h.name;
    c.hand_given = true;
    c.height_m = h.height_m;
    c.outline = h.polygon;
    addContainer(out, r, std::move(c), pts, vox);
  }
}

/// @throws Error saying that no container was found: the classes, and the largest rejected
/// surfaces (at most 8) with why each was rejected.
[[noreturn]] void throwNoContainer(const Semantics& sem, const std::set<std::string>& active,
                                   const BakeOptions& opt, double floor_m,
                                   std::vector<SurfaceCandidate>& rejected) {
  std::sort(rejected.begin(), rejected.end(),
            [](const auto& a, const auto& b) { return a.area_m2 > b.area_m2; });
  std::ostringstream m;
  m << "no container found";
  if (!opt.object.empty()) m << " for object '" << opt.object << "'";
  m << " (classes:";
  for (const auto& c : sem.classes)
    m << " " << c.name << " " << fmt(c.min_height_m) << "-" << fmt(c.max_height_m) << " m "
      << fmt(c.min_area_m2) << "-" << fmt(c.max_area_m2) << " m²"
      << (active.count(c.name) ? "" : " (not searched)") << ";";
  m << ") horizontal surfaces in the bands:";
  if (rejected.empty()) m << " none (floor taken at z = " << fmt(floor_m) << " m)";
  for (size_t n = 0; n < std::min<size_t>(8, rejected.size()); ++n)
    m << " " << fmt(rejected[n].height_m) << " m/" << fmt(rejected[n].area_m2, 3) << " m² ("
      << rejected[n].rejected_because << ")"
      << (n + 1 < std::min<size_t>(8, rejected.size()) ? "," : "");
  m << "; adjust the classes in semantics.yaml or give containers by hand";
  throw Error(m.str());
}

}  // namespace

ContainerResult extractContainers(const VoxelMap& map, const Semantics& sem,
                                  const BakeOptions& opt) {
  std::string why;
  if (!sem.isValid(&why)) throw Error("invalid semantics: " + why);
  const std::set<std::string> active = activeClasses(sem, opt);
  const SurfaceMap s = surfaceMap(map, sem, opt);

  // 1. Bare top faces in any class band.
  const std::vector<Cell> candidates = bareCandidates(s, sem);
  // 2. Components: 8-connected in xy, tops within one voxel; grown under standing objects.
  std::vector<std::vector<Cell>> groups = growGroups(s, candidates);

  ContainerResult out;
  // 3. Classify each group: the first class whose height band and area range fit.
  classifyGroups(s, sem, active, opt, groups, &out);
  // 4. Hand-given containers: every column centre inside the polygon, at the given height.
  addHandContainers(s, sem, active, &out);
  if (out.containers.empty()) throwNoContainer(sem, active, opt, s.floor_m, out.rejected);
  return out;
}

std::vector<kernels::TargetBox> targetBoxes(const Targets& t) {
  std::vector<kernels::TargetBox> boxes;
  for (size_t n = 0; n < t.points.size(); ++n) {
    const auto& p = t.points[n];
    if (boxes.empty() || t.container[n] != t.container[boxes.back().first]) {
      boxes.push_back({static_cast<int64_t>(n), 0, p[0], p[1], p[0], p[1]});
    }
    auto& b = boxes.back();
    ++b.count;
    b.min_x = std::min(b.min_x, p[0]);
    b.max_x = std::max(b.max_x, p[0]);
    b.min_y = std::min(b.min_y, p[1]);
    b.max_y = std::max(b.max_y, p[1]);
  }
  return boxes;
}

}  // namespace vantage
