#include "vantage/precompute/world.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

namespace fs = std::filesystem;

Aabb World::bounds() const { return mesh.triangleBounds(); }

size_t World::addObject(std::string name, std::string cls, const TriangleMesh& part,
                        const Eigen::Affine3d& T) {
  WorldObject obj;
  obj.name = std::move(name);
  obj.cls = std::move(cls);
  obj.first_triangle = static_cast<uint32_t>(mesh.triangles.size());
  mesh.append(part, T);
  obj.triangle_count = static_cast<uint32_t>(mesh.triangles.size()) - obj.first_triangle;
  obj.bounds = mesh.triangleBounds(obj.first_triangle, obj.triangle_count);
  objects.push_back(std::move(obj));
  return objects.size() - 1;
}

namespace {

std::string pointText(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

/// The world with only the objects flagged in `keep` (vertices renumbered).
void keepObjects(World* w, const std::vector<uint8_t>& keep) {
  TriangleMesh mesh;
  std::vector<int64_t> remap(w->mesh.vertices.size(), -1);
  std::vector<WorldObject> objects;
  for (size_t i = 0; i < w->objects.size(); ++i) {
    if (!keep[i]) continue;
    WorldObject o = w->objects[i];
    const uint32_t first = static_cast<uint32_t>(mesh.triangles.size());
    for (uint32_t t = o.first_triangle; t < o.first_triangle + o.triangle_count; ++t) {
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = w->mesh.triangles[t][k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int64_t>(mesh.vertices.size());
          mesh.vertices.push_back(w->mesh.vertices[v]);
        }
        tri[k] = static_cast<uint32_t>(remap[v]);
      }
      mesh.triangles.push_back(tri);
    }
    o.first_triangle = first;
    objects.push_back(std::move(o));
  }
  w->mesh = std::move(mesh);
  w->objects = std::move(objects);
}

}  // namespace

void boundWorld(World* w, const std::optional<Aabb>& bounds, double gap_m) {
  const size_t n = w->objects.size();
  if (n == 0) return;
  std::vector<uint8_t> keep(n, 1);
  std::string why_region;
  if (bounds) {
    for (size_t i = 0; i < n; ++i) {
      const Aabb& b = w->objects[i].bounds;
      keep[i] = !b.empty() && (b.max.array() >= bounds->min.array()).all() &&
                (b.min.array() <= bounds->max.array()).all();
    }
    why_region = "outside the bounds " + pointText(bounds->min) + " – " + pointText(bounds->max);
  } else {
    // Per axis, merge the kept objects' extents closer than gap_m; keep the group with most
    // triangles. Repeat until no axis splits the kept set any more.
    for (bool changed = true; changed;) {
      changed = false;
      for (int a = 0; a < 3; ++a) {
        std::vector<size_t> order;
        for (size_t i = 0; i < n; ++i)
          if (keep[i] && !w->objects[i].bounds.empty()) order.push_back(i);
        if (order.empty()) break;
        std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
          return w->objects[x].bounds.min[a] < w->objects[y].bounds.min[a];
        });
        std::vector<int> group(n, -1);
        std::vector<uint64_t> triangles;
        double reach = -1e300;
        for (size_t i : order) {
          const Aabb& b = w->objects[i].bounds;
          if (triangles.empty() || b.min[a] > reach + gap_m) triangles.push_back(0);
          reach = std::max(reach, b.max[a]);
          group[i] = static_cast<int>(triangles.size()) - 1;
          triangles.back() += w->objects[i].triangle_count;
        }
        if (triangles.size() < 2) continue;
        const int best = static_cast<int>(std::max_element(triangles.begin(), triangles.end()) -
                                          triangles.begin());
        for (size_t i : order)
          if (group[i] != best) {
            keep[i] = 0;
            changed = true;
          }
      }
    }
    std::ostringstream s;
    s << "more than " << gap_m << " m from the rest of the world";
    why_region = s.str();
  }
  Aabb kept;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) kept.extend(w->objects[i].bounds);
  size_t dropped = 0;
  for (size_t i = 0; i < n; ++i) {
    if (keep[i]) continue;
    ++dropped;
    const Aabb& b = w->objects[i].bounds;
    const Eigen::Vector3d c =
        b.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d((b.min + b.max) / 2);
    const std::string reason =
        "lies at " + pointText(c) + ", " + why_region +
        (bounds ? "" : " (a saved simulation state gone wrong?); give bounds to map it");
    w->warnings.push_back("object '" + w->objects[i].name + "' " + reason + "; skipped");
    w->skipped.push_back({w->objects[i].name, pointText(c), reason});
  }
  if (dropped == n)
    throw Error(w->source.string() + ": no object of the world lies " +
                    (bounds ? "inside the bounds " + pointText(bounds->min) + " – " +
                                  pointText(bounds->max) + "; widen bounds"
                            : std::string("in one region")),
                {"bounds"});
  if (dropped) keepObjects(w, keep);
}

const std::vector<std::string>& knownClasses() {
  static const std::vector<std::string> classes = {
      "wall",  "floor", "ceiling", "door", "window", "table",     "desk",    "counter",
      "chair", "shelf", "cabinet", "sofa", "bed",    "furniture", "clutter", "building"};
  return classes;
}

bool isValidClass(const std::string& cls) {
  if (cls.rfind("object:", 0) == 0) return cls.size() > 7;
  const auto& k = knownClasses();
  return std::find(k.begin(), k.end(), cls) != k.end();
}

World loadWorld(const fs::path& path, const SdfOptions& sdf) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": world file does not exist");
  if (fs::is_directory(path, ec))
    throw Error(path.string() + ": is a folder; give a world file (.yaml, .world or .sdf)");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".yaml" || ext == ".yml" || ext == ".world" || ext == ".sdf") {
    World w = ext == ".yaml" || ext == ".yml" ? loadSceneYaml(path) : loadSdfWorld(path, sdf);
    boundWorld(&w, sdf.bounds);
    return w;
  }
  throw Error(path.string() + ": unknown world format '" + ext +
              "'; use a scene .yaml (maps/FORMAT.md) or a Gazebo .world/.sdf");
}

}  // namespace vantage
