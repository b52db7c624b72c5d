// Tabletop objects for rendered frames (scene_objects.h): the catalogue, primitives, placement.
#include "vantage/precompute/scene_objects.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/precompute/ray_scene.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

/// "box:0.1x0.2x0.3" → {0.1, 0.2, 0.3}; empty when `text` is not `kind:` followed by n sizes.
std::vector<double> primitiveSizes(const std::string& text, const std::string& kind, size_t n) {
  if (text.rfind(kind + ":", 0) != 0) return {};
  std::vector<double> v;
  std::stringstream in(text.substr(kind.size() + 1));
  std::string part;
  while (std::getline(in, part, 'x')) {
    char* end = nullptr;
    const double d = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !(d > 0.001 && d < 5.0)) return {};
    v.push_back(d);
  }
  return v.size() == n ? v : std::vector<double>{};
}

bool isPrimitive(const std::string& s) {
  return s.rfind("box:", 0) == 0 || s.rfind("cylinder:", 0) == 0 || s.rfind("sphere:", 0) == 0;
}

}  // namespace

ObjectCatalog loadObjectCatalog(const fs::path& yaml, const fs::path& objects_dir) {
  ObjectCatalog cat;
  cat.source = yaml;
  cat.objects_dir = objects_dir;
  YAML::Node root;
  try {
    root = YAML::Load(readSmallFile(yaml, 64u << 20, "object catalogue"));
  } catch (const YAML::ParserException& e) {
    throw Error(yaml.string() + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  } catch (const YAML::Exception&) {
    throw Error(yaml.string() + ": object catalogue cannot be read");
  }
  auto fail = [&](const YAML::Node& n, const std::string& msg) {
    throw Error(yaml.string() + ":" + std::to_string(n.Mark().line + 1) + ": " + msg);
  };
  if (!root.IsMap() || !root["vantage_objects"] || !root["objects"] || !root["objects"].IsMap())
    throw Error(yaml.string() +
                ": not an object catalogue (needs vantage_objects: 1 and objects:)");
  try {
    if (root["vantage_objects"].as<int>() != 1)
      fail(root["vantage_objects"], "unsupported vantage_objects version (this vantage reads 1)");
    // yaml-cpp keeps a key given twice as two entries: each would be trained (and placed).
    std::map<std::string, int> first_line;
    for (const auto& kv : root["objects"]) {
      CatalogObject o;
      o.name = kv.first.as<std::string>();
      const auto [at, fresh] = first_line.emplace(o.name, kv.first.Mark().line + 1);
      if (!fresh)
        fail(kv.first, "object '" + o.name + "' is listed twice (first at line " +
                           std::to_string(at->second) + "); give each object one name");
      const YAML::Node& e = kv.second;
      if (!e.IsMap()) fail(e, "object '" + o.name + "' must be a mapping");
      std::set<std::string> keys;
      for (const auto& f : e) {
        const auto key = f.first.as<std::string>();
        if (!keys.insert(key).second)
          fail(f.first, "object '" + o.name + "': key '" + key + "' is given twice");
        if (key != "class" && key != "file" && key != "scale" && key != "up" && key != "primitive")
          fail(f.first, "object '" + o.name + "': unknown key '" + key +
                            "' (class, file, scale, up, primitive)");
      }
      if (!e["class"]) fail(e, "object '" + o.name + "' needs a class");
      o.cls = e["class"].as<std::string>();
      if (e["file"]) o.file = objects_dir / e["file"].as<std::string>();
      if (e["primitive"]) o.primitive = e["primitive"].as<std::string>();
      if (o.file.empty() == o.primitive.empty())
        fail(e, "object '" + o.name + "' needs exactly one of file and primitive");
      if (e["scale"]) o.scale = e["scale"].as<double>();
      if (!(o.scale > 0 && o.scale < 100)) fail(e, "object '" + o.name + "': scale must be > 0");
      const std::string up = e["up"] ? e["up"].as<std::string>() : "z";
      if (up != "z" && up != "y") fail(e, "object '" + o.name + "': up must be z or y");
      o.up = up[0];
      cat.objects.push_back(std::move(o));
    }
  } catch (const YAML::Exception& e) {
    throw Error(yaml.string() + ":" + std::to_string(e.mark.line + 1) +
                ": wrong type in the object catalogue");
  }
  return cat;
}

CatalogObject ObjectCatalog::find(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return o;
  if (isPrimitive(name)) {
    CatalogObject o;
    o.name = name;
    o.cls = name.substr(0, name.find(':'));
    o.primitive = name;
    return o;
  }
  std::string list;
  for (const auto& o : objects) list += (list.empty() ? "" : ", ") + o.name;
  throw Error("unknown object '" + name + "'; use one of " + list + " (" + source.string() +
              "), or a primitive box:LxWxH, cylinder:RxH, sphere:R in metres");
}

TriangleMesh objectMesh(const CatalogObject& o) {
  TriangleMesh raw;
  if (!o.primitive.empty()) {
    if (auto b = primitiveSizes(o.primitive, "box", 3); !b.empty())
      raw = makeBox({b[0], b[1], b[2]});
    else if (auto c = primitiveSizes(o.primitive, "cylinder", 2); !c.empty())
      raw = makeCylinder(c[0], c[1]);
    else if (auto s = primitiveSizes(o.primitive, "sphere", 1); !s.empty())
      raw = makeSphere(s[0]);
    else
      throw Error("object '" + o.name + "': malformed primitive '" + o.primitive +
                  "'; use box:LxWxH, cylinder:RxH or sphere:R with sizes in metres (0.001 to 5)");
  } else {
    std::error_code ec;
    if (!fs::is_regular_file(o.file, ec))
      throw Error(o.file.string() + ": mesh of object '" + o.name +
                  "' does not exist; point --objects-dir at the folder of ../shared/data/objects");
    raw = loadMeshFile(o.file);
  }
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() *= o.scale;
  if (o.up == 'y') T = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) * T;  // y up → z up
  TriangleMesh m;
  m.append(raw, T);
  const Aabb b = m.triangleBounds();
  if (b.empty()) throw Error("object '" + o.name + "' has no triangles");
  const Eigen::Vector3d shift(-(b.min.x() + b.max.x()) / 2, -(b.min.y() + b.max.y()) / 2,
                              -b.min.z());
  TriangleMesh out;
  out.append(m, Eigen::Affine3d(Eigen::Translation3d(shift)));
  return out;
}

ObjectRequest parseObjectRequest(const std::string& text) {
  auto bad = [&]() {
    return Error("--object '" + text +
                 "': expected NAME@X,Y[,YAW] (metres, radians) or NAME@#CELL[,YAW] (a container "
                 "cell of --bundle)");
  };
  const auto at = text.rfind('@');
  if (at == std::string::npos || at == 0 || at + 1 >= text.size()) throw bad();
  ObjectRequest r;
  r.name = text.substr(0, at);
  std::string rest = text.substr(at + 1);
  std::vector<std::string> parts;
  std::stringstream in(rest);
  for (std::string p; std::getline(in, p, ',');) parts.push_back(p);
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(d)) throw bad();
    return d;
  };
  if (!parts.empty() && !parts[0].empty() && parts[0][0] == '#') {
    if (parts.size() > 2) throw bad();
    const std::string digits = parts[0].substr(1);
    if (digits.empty() || digits.size() > 12 ||
        !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw bad();
    r.by_cell = true;
    r.cell = std::stoll(digits);
    if (parts.size() == 2) r.yaw_rad = number(parts[1]);
    return r;
  }
  if (parts.size() < 2 || parts.size() > 3) throw bad();
  r.x_m = number(parts[0]);
  r.y_m = number(parts[1]);
  if (parts.size() == 3) r.yaw_rad = number(parts[2]);
  return r;
}

struct ObjectPlacer::Impl {
  Impl(const World& w, const Semantics& s, double floor)
      : scene(w.mesh), world(&w), semantics(s), floor_height_m(floor), top(w.bounds().max.z()) {}
  RayScene scene;
  const World* world;
  Semantics semantics;
  double floor_height_m;
  double top;
};

ObjectPlacer::ObjectPlacer(const World& world, const Semantics& semantics, double floor_height_m)
    : impl_(std::make_unique<Impl>(world, semantics, floor_height_m)) {}

ObjectPlacer::~ObjectPlacer() = default;

namespace {
const std::set<std::string> kNotContainers = {"floor", "wall",   "ceiling",
                                              "door",  "window", "building"};
}  // namespace

bool ObjectPlacer::surfaceAt(double x, double y, double from_z, double* z, size_t* object,
                             bool* horizontal) const {
  const float o[3] = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(from_z)};
  const float d[3] = {0, 0, -1};
  RayScene::Hit hit;
  impl_->scene.intersect(o, d, 1, 1e5f, &hit);
  if (!std::isfinite(hit.t)) return false;
  *z = from_z - hit.t;
  *horizontal = std::abs(hit.normal[2]) > 0.9f;
  *object = SIZE_MAX;
  const auto& objs = impl_->world->objects;
  for (size_t i = 0; i < objs.size(); ++i)
    if (hit.primitive >= objs[i].first_triangle &&
        hit.primitive < objs[i].first_triangle + objs[i].triangle_count)
      *object = i;
  return true;
}

PlacedObject ObjectPlacer::place(World* world, const CatalogObject& object, double x, double y,
                                 double yaw, double below_z) const {
  std::ostringstream where;
  where << "object '" << object.name << "' at (" << x << ", " << y << ")";
  const auto& objs = impl_->world->objects;
  // Down from above everything (or from just above a given cell), surface after surface: the
  // first horizontal one of a container (not a floor, wall or ceiling, at a container class's
  // height) carries the object; a ceiling or a shelf's top board above it is passed through.
  double from = std::isfinite(below_z) ? below_z : impl_->top + 1.0;
  double z = 0;
  size_t support = SIZE_MAX;
  bool found = false;
  std::string first;  // the first horizontal surface met, for the message
  double first_height = 0;
  std::string bands;
  for (const auto& c : impl_->semantics.classes) {
    std::ostringstream band;
    band << c.name << " " << c.min_height_m << "-" << c.max_height_m << " m";
    bands += (bands.empty() ? "" : ", ") + band.str();
  }
  for (int hits = 0; hits < 256 && !found; ++hits) {
    size_t obj = SIZE_MAX;
    bool horizontal = false;
    if (!surfaceAt(x, y, from, &z, &obj, &horizontal)) break;
    from = z - 1e-4;
    if (!horizontal) continue;
    const std::string cls = obj < objs.size() ? objs[obj].cls : "?";
    const double height = z - impl_->floor_height_m;
    if (first.empty()) {
      std::ostringstream f;
      f << (obj < objs.size() ? objs[obj].name : std::string("?")) << "' (" << cls;
      first = f.str();
      first_height = height;
    }
    if (kNotContainers.count(cls)) continue;
    for (const auto& c : impl_->semantics.classes)
      // Container bands are for voxel tops (the true top rounded up to the map resolution):
      // allow one coarse voxel below the band.
      if (height >= c.min_height_m - 0.1 && height <= c.max_height_m + 0.01) found = true;
    if (found) support = obj;
  }
  if (!found) {
    if (first.empty())
      throw Error(where.str() + ": nothing is under it; place it on a container of the world");
    std::ostringstream e;
    e << where.str() << ": the surface there is '" << first << ", " << std::fixed
      << std::setprecision(2) << (std::abs(first_height) < 0.005 ? 0.0 : first_height)
      << std::defaultfloat << " m above the floor), and nothing under it is a container (" << bands
      << "); give a point on a table, desk or counter top";
    throw Error(e.str());
  }
  PlacedObject p;
  p.name = object.name;
  p.cls = object.cls;
  p.support = support < objs.size() ? objs[support].name : "?";
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.yaw_rad = yaw;
  const Eigen::Affine3d T =
      Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  int copy = 0;
  for (const auto& o : world->objects)
    if (o.name.rfind(object.name, 0) == 0) ++copy;
  std::ostringstream name;  // mug, mug_1, mug_2, ...
  name << object.name;
  if (copy) name << "_" << copy;
  p.world_object = world->addObject(name.str(), "object:" + object.cls, objectMesh(object), T);
  return p;
}

double worldFloorHeight(const World& world, double x, double y) {
  double floor = -1e300;
  for (const auto& pl : world.planes)
    if (pl.z_m < 0.5) floor = std::max(floor, pl.z_m);
  for (const auto& o : world.objects) {
    if (o.cls != "floor" || o.bounds.empty()) continue;
    if (x < o.bounds.min.x() || x > o.bounds.max.x() || y < o.bounds.min.y() ||
        y > o.bounds.max.y() || o.bounds.max.z() >= 0.5)
      continue;
    floor = std::max(floor, o.bounds.max.z());
  }
  return floor > -1e299 ? floor : 0.0;
}

}  // namespace vantage
