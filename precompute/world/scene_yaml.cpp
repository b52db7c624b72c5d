// The project's YAML scene format, maps/FORMAT.md. Strict: unknown keys, wrong types and missing
// fields are errors naming file:line:column.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <regex>
#include <set>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/precompute/world.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

class SceneReader {
 public:
  explicit SceneReader(fs::path file) : file_(std::move(file)) {}

  World read() {
    YAML::Node root;
    try {
      root = YAML::Load(readSmallFile(file_, 64u << 20, "world file"));
    } catch (const YAML::ParserException& e) {
      throw Error(file_.string() + ":" + std::to_string(e.mark.line + 1) +
                  ": invalid YAML: " + e.msg);
    } catch (const YAML::Exception& e) {
      throw Error(file_.string() + ": cannot be read: " + e.what());
    }
    if (!root.IsMap()) fail(root, "a world file must be a YAML mapping (see maps/FORMAT.md)");
    checkKeys(root, {"vantage_world", "name", "description", "templates", "objects", "start_poses"},
              "the world");
    const double version = number(require(root, "vantage_world", "the world"), "vantage_world");
    if (version != 1)
      fail(root["vantage_world"], "unsupported vantage_world version " +
                                      printable(root["vantage_world"].Scalar(), 20) +
                                      " (this vantage reads version 1)");
    world_.source = file_;
    world_.input_files.push_back(file_);
    world_.name = text(require(root, "name", "the world"), "name");
    if (!std::regex_match(world_.name, std::regex("[a-z0-9_]+")))
      fail(root["name"], "name '" + world_.name + "' must match [a-z0-9_]+");
    if (root["description"]) world_.description = text(root["description"], "description");
    if (const YAML::Node t = root["templates"]) {
      if (!t.IsMap()) fail(t, "'templates' must be a mapping name → {class, parts}");
      for (const auto& kv : t) templates_[kv.first.as<std::string>()] = kv.second;
    }
    const YAML::Node objs = require(root, "objects", "the world");
    if (!objs.IsSequence() || objs.size() == 0)
      fail(objs, "'objects' must be a non-empty list of elements");
    for (const auto& e : objs) element(e, Eigen::Affine3d::Identity(), "", 0);
    if (const YAML::Node sp = root["start_poses"]) {
      if (!sp.IsMap()) fail(sp, "'start_poses' must map names to [x, y, yaw]");
      for (const auto& kv : sp) {
        const auto v = numbers(kv.second, "start pose " + kv.first.as<std::string>(), 3);
        world_.start_poses[kv.first.as<std::string>()] = Pose2{v[0], v[1], v[2]};
      }
    }
    return std::move(world_);
  }

 private:
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const {
    const auto m = n.Mark();
    std::string where = file_.string();
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw Error(where + ": " + msg);
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, what + " is missing the required key '" + key + "'");
    return n;
  }

  void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& what) const {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(kv.first, "a key in " + what + " is not a name");
      const std::string& key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first,
             "unknown key '" + printable(key) + "' in " + what + " (allowed: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, what + " must be finite");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(n, what + " must be a number, not '" + printable(n.Scalar(), 40) + "'");
    }
  }

  double positive(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v <= 0) fail(n, what + " must be > 0");
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a string");
    return n.Scalar();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      fail(n, what + " must be a list of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& x : n) v.push_back(number(x, what));
    return v;
  }

  Eigen::Affine3d localTransform(const YAML::Node& e, const std::string& what) const {
    Pose6 p;
    if (const YAML::Node pose = e["pose"]) {
      const auto v = numbers(pose, what + " pose", 6);
      p = Pose6{v[0], v[1], v[2], v[3], v[4], v[5]};
    }
    Eigen::Affine3d T(poseToTransform(p));
    if (const YAML::Node s = e["scale"]) {
      Eigen::Vector3d scale;
      if (s.IsScalar()) {
        scale.setConstant(positive(s, what + " scale"));
      } else {
        const auto v = numbers(s, what + " scale", 3);
        scale = Eigen::Vector3d(v[0], v[1], v[2]);
        if ((scale.array() <= 0).any()) fail(s, what + " scale must be > 0 on every axis");
      }
      T = T * Eigen::Scaling(scale);
    }
    return T;
  }

  /// The element's class: its own (checked), else its template's or group's.
  std::string elementClass(const YAML::Node& e, const std::string& parent_cls) {
    std::string cls = parent_cls;
    if (e["class"]) {
      cls = text(e["class"], "class");
      if (!isValidClass(cls)) {
        std::string list;
        for (const auto& c : knownClasses()) list += (list.empty() ? "" : ", ") + c;
        fail(e["class"], "unknown class '" + cls + "' (use one of " + list + ", object:<name>)");
      }
    }
    return cls;
  }

  /// A template's parts, placed at T as one object named `name`.
  void instantiate(const YAML::Node& t, const YAML::Node& e, const Eigen::Affine3d& T,
                   const std::string& cls, int depth, const std::string& name) {
    const std::string tname = text(t, "template");
    auto it = templates_.find(tname);
    if (it == templates_.end()) fail(t, "unknown template '" + tname + "'");
    const YAML::Node& tpl = it->second;
    if (!tpl.IsMap()) fail(tpl, "template '" + tname + "' must be a mapping {class, parts}");
    checkKeys(tpl, {"class", "parts"}, "template '" + tname + "'");
    std::string tcls = cls;
    if (!e["class"] && tpl["class"]) {
      tcls = text(tpl["class"], "class");
      if (!isValidClass(tcls)) fail(tpl["class"], "unknown class '" + tcls + "'");
    }
    const YAML::Node parts = require(tpl, "parts", "template '" + tname + "'");
    if (!parts.IsSequence()) fail(parts, "template parts must be a list of elements");
    ++template_depth_;
    group(parts, T, tcls, depth, name);
    --template_depth_;
  }

  /// The mesh of a box, cylinder, sphere, wall or mesh file; a wall places itself (T_geom).
  TriangleMesh shape(const YAML::Node& e, const std::string& what, const Eigen::Affine3d& T,
                     Eigen::Affine3d* T_geom) {
    TriangleMesh mesh;
    if (const YAML::Node b = e["box"]) {
      checkKeys(b, {"size"}, "box");
      const auto s = numbers(require(b, "size", "box"), "box size", 3);
      if (s[0] <= 0 || s[1] <= 0 || s[2] <= 0) fail(b, "box size must be > 0 on every axis");
      mesh = makeBox(Eigen::Vector3d(s[0], s[1], s[2]));
    } else if (const YAML::Node c = e["cylinder"]) {
      checkKeys(c, {"radius", "length"}, "cylinder");
      mesh = makeCylinder(positive(require(c, "radius", "cylinder"), "cylinder radius"),
                          positive(require(c, "length", "cylinder"), "cylinder length"));
    } else if (const YAML::Node s = e["sphere"]) {
      checkKeys(s, {"radius"}, "sphere");
      mesh = makeSphere(positive(require(s, "radius", "sphere"), "sphere radius"));
    } else if (const YAML::Node w = e["wall"]) {
      checkKeys(w, {"from", "to", "thickness", "height"}, "wall");
      const auto a = numbers(require(w, "from", "wall"), "wall from", 2);
      const auto b = numbers(require(w, "to", "wall"), "wall to", 2);
      const double t = w["thickness"] ? positive(w["thickness"], "wall thickness") : 0.1;
      const double h = w["height"] ? positive(w["height"], "wall height") : 2.5;
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      if (len <= 0) fail(w, "wall from and to are the same point");
      mesh = makeBox(Eigen::Vector3d(len + t, t, h));
      Pose6 p{
          (a[0] + b[0]) / 2, (a[1] + b[1]) / 2, h / 2, 0, 0, std::atan2(b[1] - a[1], b[0] - a[0])};
      *T_geom = T * poseToTransform(p);
    } else if (const YAML::Node m = e["mesh"]) {
      checkKeys(m, {"path"}, "mesh");
      fs::path p = text(require(m, "path", "mesh"), "mesh path");
      if (p.is_relative()) p = file_.parent_path() / p;
      try {
        mesh = loadMeshFile(p);
      } catch (const Error& err) {
        fail(m, what + ": " + err.what());
      }
      world_.input_files.push_back(p);
    }
    return mesh;
  }

  void element(const YAML::Node& e, const Eigen::Affine3d& T_parent, const std::string& parent_cls,
               int depth) {
    if (!e.IsMap()) fail(e, "an element must be a mapping (see maps/FORMAT.md)");
    // Templates and YAML aliases multiply: ten uses of a template of ten uses of ... is a short
    // file that expands without end. Count every element expanded, not only those written.
    if (++elements_ > kMaxElements)
      fail(e, "the world expands to more than " + std::to_string(kMaxElements) +
                  " elements (templates or YAML aliases used many times over?)");
    if (depth > 16)
      fail(e, "templates or groups nest more than 16 deep (a template using itself?)");
    const std::string what =
        e["name"] ? "element '" + text(e["name"], "name") + "'" : std::string("an element");
    checkKeys(e,
              {"name", "class", "pose", "scale", "box", "cylinder", "sphere", "mesh", "wall",
               "template", "group"},
              what);
    int kinds = 0;
    for (const char* k : {"box", "cylinder", "sphere", "mesh", "wall", "template", "group"})
      kinds += e[k] ? 1 : 0;
    if (kinds != 1)
      fail(e, what + " needs exactly one of box, cylinder, sphere, mesh, wall, template, group");
    const std::string cls = elementClass(e, parent_cls);
    std::string name;
    if (e["name"]) {
      name = text(e["name"], "name");
      // Names inside templates repeat with every instance; only top-level names must be unique.
      if (template_depth_ == 0 && !names_.insert(name).second)
        fail(e["name"], "duplicate element name '" + name + "'");
    }
    const Eigen::Affine3d T = T_parent * localTransform(e, what);

    if (const YAML::Node t = e["template"]) {
      instantiate(t, e, T, cls, depth, name);
      return;
    }
    if (const YAML::Node g = e["group"]) {
      if (!g.IsSequence()) fail(g, "'group' must be a list of elements");
      group(g, T, cls, depth, name);
      return;
    }
    if (cls.empty())
      fail(e, what +
                  " has no class (give 'class', or use it inside a template "
                  "with one)");
    Eigen::Affine3d T_geom = T;
    const TriangleMesh mesh = shape(e, what, T, &T_geom);
    world_.addObject(name.empty() ? generatedName(cls) : uniqueName(name), cls, mesh, T_geom);
  }

  void group(const YAML::Node& parts, const Eigen::Affine3d& T, const std::string& cls, int depth,
             const std::string& name) {
    // The parts of a template instance or group become one object (one chair, not its legs).
    const size_t first = world_.objects.size();
    for (const auto& p : parts) element(p, T, cls, depth + 1);
    if (world_.objects.size() == first) return;
    WorldObject merged = world_.objects[first];
    merged.name = name.empty() ? generatedName(merged.cls) : uniqueName(name);
    for (size_t i = first + 1; i < world_.objects.size(); ++i) {
      merged.triangle_count += world_.objects[i].triangle_count;
      merged.bounds.extend(world_.objects[i].bounds);
      if (world_.objects[i].cls != merged.cls) {
        // Mixed classes inside one instance: keep the parts separate, prefixed by its name.
        for (size_t j = first; j < world_.objects.size(); ++j)
          world_.objects[j].name = merged.name + "/" + world_.objects[j].name;
        return;
      }
    }
    world_.objects.resize(first);
    world_.objects.push_back(std::move(merged));
  }

  // Unnamed elements are called <class>#N; repeated template-part names get a _N suffix.
  std::string generatedName(const std::string& cls) {
    return uniqueName(cls + "#" + std::to_string(++generated_[cls]));
  }
  std::string uniqueName(const std::string& base) {
    std::string n = base;
    for (int i = 1; !used_.insert(n).second; ++i) n = base + "_" + std::to_string(i);
    return n;
  }

  fs::path file_;
  World world_;
  std::set<std::string> used_;
  std::map<std::string, int> generated_;
  std::map<std::string, YAML::Node> templates_;
  std::set<std::string> names_;
  int template_depth_ = 0;
  static constexpr int64_t kMaxElements = 250'000;
  int64_t elements_ = 0;
};

}  // namespace

World loadSceneYaml(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": world file does not exist");
  try {
    return SceneReader(path).read();
  } catch (const YAML::Exception& e) {
    // A node of a shape the reader did not check first (a mapping used as a name, ...).
    throw Error(path.string() + ":" + std::to_string(e.mark.line + 1) +
                ": a value of the wrong kind here (a list or mapping where a name or number "
                "belongs; see maps/FORMAT.md)");
  }
}

}  // namespace vantage
