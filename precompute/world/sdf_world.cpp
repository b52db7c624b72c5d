// Gazebo SDF worlds: <model>/<include> trees with model:// URIs, nested poses, <scale>, and
// box/cylinder/sphere/plane/mesh geometry. Conventions: shared/data/SOURCES.md.
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/precompute/world.h"

namespace vantage {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), ::tolower);
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// A semantic class from model and instance names (AWS RoboMaker and gazebo_models naming).
std::string guessClass(const std::string& names) {
  const std::string n = lower(names);
  auto has = [&](const char* k) { return n.find(k) != std::string::npos; };
  if (has("portrait") || has("picture") || has("tableware") || has("utensil") || has("tablet") ||
      has("ball") || has("dumbbell") || has("handle") || has("vase") || has("plant"))
    return "clutter";
  if (has("ground_plane") || has("floor") || has("carpet")) return "floor";
  if (has("ceiling")) return "ceiling";
  if (has("wall")) return "wall";
  if (has("door")) return "door";
  if (has("window") || has("curtain")) return "window";
  if (has("counter") || has("cookingbench") || has("kitchencabinet")) return "counter";
  if (has("desk")) return "desk";
  if (has("table")) return "table";
  if (has("nightstand") || has("cabinet") || has("drawer") || has("dresser")) return "cabinet";
  if (has("chair") || has("stool")) return "chair";
  if (has("shelf") || has("shoerack") || has("rack")) return "shelf";
  if (has("sofa") || has("couch")) return "sofa";
  if (has("bed")) return "bed";
  if (has("cafe") || has("building") || has("house")) return "building";
  return "furniture";
}

class SdfReader {
 public:
  SdfReader(fs::path file, const SdfOptions& options) : file_(std::move(file)), opt_(options) {
    const fs::path dir = fs::absolute(file_).parent_path();
    search_ = opt_.model_path;
    search_.push_back(dir.parent_path() / "models");
    search_.push_back(dir / "models");
    if (const char* env = std::getenv("GAZEBO_MODEL_PATH")) {
      std::stringstream ss(env);
      std::string item;
      while (std::getline(ss, item, ':'))
        if (!item.empty()) search_.push_back(item);
    }
    if (opt_.geometry != "visual" && opt_.geometry != "collision")
      throw Error("geometry must be 'visual' or 'collision', not '" + opt_.geometry + "'");
  }

  World read() {
    world_.source = file_;
    world_.input_files.push_back(file_);
    tinyxml2::XMLDocument doc;
    parse(file_, &doc);
    const XMLElement* sdf = doc.FirstChildElement("sdf");
    if (!sdf) throw Error(file_.string() + ": not an SDF file (no <sdf> root element)");
    const XMLElement* w = sdf->FirstChildElement("world");
    if (!w) throw Error(file_.string() + ": SDF file has no <world>; give a world, not a model");
    world_.name = w->Attribute("name") ? w->Attribute("name") : file_.stem().string();
    if (world_.name == "default") world_.name = file_.stem().string();
    for (const XMLElement* e = w->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "model") {
        model(e, Eigen::Affine3d::Identity(), fs::absolute(file_).parent_path(), file_, "",
              nullptr);
      } else if (tag == "include") {
        include(e, Eigen::Affine3d::Identity(), file_, "");
      } else if (tag == "actor") {
        world_.warnings.push_back(where(file_, e) + ": <actor> '" + attr(e, "name") +
                                  "' ignored (animated, not part of a static map)");
      }
    }
    if (world_.objects.empty() && world_.planes.empty())
      throw Error(file_.string() + ": the world has no geometry");
    return std::move(world_);
  }

 private:
  static std::string attr(const XMLElement* e, const char* name) {
    const char* v = e->Attribute(name);
    return v ? v : "";
  }
  static std::string where(const fs::path& f, const XMLElement* e) {
    return f.string() + ":" + std::to_string(e->GetLineNum());
  }
  static std::string childText(const XMLElement* e, const char* name) {
    const XMLElement* c = e->FirstChildElement(name);
    return c && c->GetText() ? trim(c->GetText()) : "";
  }

  void parse(const fs::path& f, tinyxml2::XMLDocument* doc) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw Error(f.string() + ": cannot be read");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    // Some Gazebo worlds (cafe.world) put a comment before <?xml ...?>, which XML forbids;
    // the declaration carries nothing we need, so drop it wherever it is.
    const auto decl = text.find("<?xml");
    if (decl != std::string::npos) {
      const auto end = text.find("?>", decl);
      if (end != std::string::npos) text.erase(decl, end + 2 - decl);
    }
    if (doc->Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
      throw Error(f.string() + ":" + std::to_string(doc->ErrorLineNum()) +
                  ": invalid XML: " + doc->ErrorStr());
    world_.input_files.push_back(f);
  }

  std::vector<double> numbers(const fs::path& f, const XMLElement* e, size_t n) const {
    std::vector<double> v;
    std::stringstream ss(e && e->GetText() ? e->GetText() : "");
    double x;
    while (ss >> x) v.push_back(x);
    if (v.size() != n || !ss.eof())
      throw Error(where(f, e) + ": <" + e->Name() + "> needs " + std::to_string(n) + " numbers");
    return v;
  }

  /// The <pose> child of e relative to e's parent frame (identity when absent).
  Eigen::Affine3d pose(const fs::path& f, const XMLElement* e) const {
    const XMLElement* p = e->FirstChildElement("pose");
    if (!p) return Eigen::Affine3d::Identity();
    for (const char* a : {"frame", "relative_to"})
      if (!attr(p, a).empty())
        throw Error(where(f, p) + ": <pose " + a + "='" + attr(p, a) +
                    "'> is not supported; only poses relative to the parent element are");
    if (attr(p, "rotation_format") == "quat_xyzw")
      throw Error(where(f, p) + ": quaternion poses are not supported; use x y z roll pitch yaw");
    auto v = numbers(f, p, 6);
    if (attr(p, "degrees") == "true")
      for (int i = 3; i < 6; ++i) v[i] *= M_PI / 180.0;
    return Eigen::Affine3d(poseToTransform(Pose6{v[0], v[1], v[2], v[3], v[4], v[5]}));
  }

  /// Folder of model NAME on the search path, or empty.
  fs::path findModel(const std::string& name) const {
    std::error_code ec;
    for (const auto& dir : search_)
      if (fs::is_directory(dir / name, ec)) return dir / name;
    return {};
  }

  std::string searchList() const {
    std::string s;
    for (const auto& d : search_) s += (s.empty() ? "" : ", ") + d.string();
    return s;
  }

  /// Resolves a URI in a model folder: model://NAME/rest, file://path, absolute or relative.
  fs::path resolve(const fs::path& f, const XMLElement* e, const std::string& uri,
                   const fs::path& model_dir) const {
    if (uri.rfind("model://", 0) == 0) {
      const std::string rest = uri.substr(8);
      const auto slash = rest.find('/');
      const std::string name = rest.substr(0, slash);
      const fs::path dir = findModel(name);
      if (dir.empty())
        throw Error(where(f, e) + ": cannot resolve '" + uri + "': no folder '" + name +
                        "' in the model path (" + searchList() +
                        "); add its parent folder to model_path or GAZEBO_MODEL_PATH",
                    {"model_path"});
      return slash == std::string::npos ? dir : dir / rest.substr(slash + 1);
    }
    fs::path p = uri.rfind("file://", 0) == 0 ? fs::path(uri.substr(7)) : fs::path(uri);
    if (p.is_absolute()) return p;
    std::error_code ec;
    if (fs::exists(model_dir / p, ec)) return model_dir / p;
    const fs::path world_dir = fs::absolute(file_).parent_path();
    if (fs::exists(world_dir / p, ec)) return world_dir / p;
    return model_dir / p;
  }

  void include(const XMLElement* inc, const Eigen::Affine3d& T_parent, const fs::path& f,
               const std::string& scope) {
    const std::string uri = childText(inc, "uri");
    if (uri.empty()) throw Error(where(f, inc) + ": <include> without <uri>");
    const std::string instance = childText(inc, "name");
    if (uri == "model://sun") return;  // a light
    if (uri == "model://ground_plane" && findModel("ground_plane").empty()) {
      // Gazebo ships this model; it is the plane z = 0 of its frame.
      const Eigen::Affine3d T = T_parent * pose(f, inc);
      world_.planes.push_back(
          {instance.empty() ? "ground_plane" : instance, "floor", T.translation().z()});
      world_.warnings.push_back(where(f, inc) +
                                ": model://ground_plane not in the model path; using Gazebo's "
                                "built-in ground plane (z = " +
                                std::to_string(T.translation().z()) + " m)");
      return;
    }
    const fs::path dir = resolve(f, inc, uri, fs::absolute(f).parent_path());
    fs::path sdf_file = dir / "model.sdf";
    std::error_code ec;
    if (fs::exists(dir / "model.config", ec)) {
      tinyxml2::XMLDocument cfg;
      parse(dir / "model.config", &cfg);
      // Several <sdf version=...> entries may be listed: take the newest one that exists.
      double best = -1;
      if (const XMLElement* m = cfg.FirstChildElement("model"))
        for (const XMLElement* s = m->FirstChildElement("sdf"); s;
             s = s->NextSiblingElement("sdf")) {
          if (!s->GetText() || !fs::exists(dir / trim(s->GetText()), ec)) continue;
          const double version = s->DoubleAttribute("version", 0.0);
          if (version > best) {
            best = version;
            sdf_file = dir / trim(s->GetText());
          }
        }
    }
    if (!fs::exists(sdf_file, ec))
      throw Error(where(f, inc) + ": model '" + uri + "' has no " + sdf_file.string());
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    parse(sdf_file, doc.get());
    const XMLElement* sdf = doc->FirstChildElement("sdf");
    const XMLElement* m = sdf ? sdf->FirstChildElement("model") : nullptr;
    if (!m) throw Error(sdf_file.string() + ": no <sdf><model> element");
    // An <include>'s <pose> replaces the included model's own pose.
    const bool has_pose = inc->FirstChildElement("pose") != nullptr;
    const Eigen::Affine3d T = has_pose ? Eigen::Affine3d(T_parent * pose(f, inc)) : T_parent;
    const std::string name = !instance.empty() ? instance : attr(m, "name");
    model(m, T, dir, sdf_file, scope.empty() ? name : scope + "::" + name, has_pose ? &T : nullptr);
    docs_.push_back(std::move(doc));
  }

  /// @param[in] T_override when set, the model's own <pose> is ignored (an include gave one).
  void model(const XMLElement* m, const Eigen::Affine3d& T_parent, const fs::path& dir,
             const fs::path& f, std::string scope, const Eigen::Affine3d* T_override) {
    const std::string name = attr(m, "name");
    if (scope.empty()) scope = name;
    const std::string cls = guessClass(scope + " " + name);
    const Eigen::Affine3d T = T_override ? *T_override : Eigen::Affine3d(T_parent * pose(f, m));
    for (const XMLElement* e = m->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "link") {
        const Eigen::Affine3d T_link = T * pose(f, e);
        for (const XMLElement* g = e->FirstChildElement(opt_.geometry.c_str()); g;
             g = g->NextSiblingElement(opt_.geometry.c_str())) {
          const XMLElement* geom = g->FirstChildElement("geometry");
          if (!geom) continue;
          // Objects are called by their instance; a second geometry of it gets its full path.
          std::string object_name = scope;
          if (!object_names_.insert(object_name).second) {
            object_name = scope + "::" + attr(e, "name") + "::" + attr(g, "name");
            for (int i = 2; !object_names_.insert(object_name).second; ++i)
              object_name =
                  scope + "::" + attr(e, "name") + "::" + attr(g, "name") + "#" + std::to_string(i);
          }
          geometry(geom, T_link * pose(f, g), dir, f, object_name, cls);
        }
      } else if (tag == "model") {
        model(e, T, dir, f, scope + "::" + attr(e, "name"), nullptr);
      } else if (tag == "include") {
        include(e, T, f, scope);
      }
    }
  }

  void geometry(const XMLElement* geom, const Eigen::Affine3d& T, const fs::path& dir,
                const fs::path& f, const std::string& name, const std::string& cls) {
    for (const XMLElement* g = geom->FirstChildElement(); g; g = g->NextSiblingElement()) {
      const std::string kind = g->Name();
      if (kind == "box") {
        const auto s = numbers(f, g->FirstChildElement("size"), 3);
        world_.addObject(name, cls, makeBox(Eigen::Vector3d(s[0], s[1], s[2])), T);
      } else if (kind == "cylinder") {
        const double r = numbers(f, g->FirstChildElement("radius"), 1)[0];
        const double l = numbers(f, g->FirstChildElement("length"), 1)[0];
        world_.addObject(name, cls, makeCylinder(r, l), T);
      } else if (kind == "sphere") {
        world_.addObject(name, cls, makeSphere(numbers(f, g->FirstChildElement("radius"), 1)[0]),
                         T);
      } else if (kind == "plane") {
        Eigen::Vector3d n(0, 0, 1);
        if (const XMLElement* ne = g->FirstChildElement("normal")) {
          const auto v = numbers(f, ne, 3);
          n = Eigen::Vector3d(v[0], v[1], v[2]);
        }
        n = T.linear() * n;
        if (std::abs(n.normalized().z()) < 0.999)
          throw Error(where(f, g) + ": only horizontal <plane>s are supported");
        world_.planes.push_back({name, "floor", T.translation().z()});
      } else if (kind == "mesh") {
        const XMLElement* uri = g->FirstChildElement("uri");
        if (!uri || !uri->GetText()) throw Error(where(f, g) + ": <mesh> without <uri>");
        const fs::path p = resolve(f, uri, trim(uri->GetText()), dir);
        Eigen::Vector3d scale(1, 1, 1);
        if (const XMLElement* s = g->FirstChildElement("scale")) {
          const auto v = numbers(f, s, 3);
          scale = Eigen::Vector3d(v[0], v[1], v[2]);
        }
        const TriangleMesh* mesh = nullptr;
        try {
          mesh = &loadMeshFile(p);
        } catch (const Error& e) {
          throw Error(where(f, g) + ": " + e.what());
        }
        world_.input_files.push_back(p);
        world_.addObject(name, cls, *mesh, T * Eigen::Scaling(scale));
      } else {
        world_.warnings.push_back(where(f, g) + ": <" + kind + "> geometry of '" + name +
                                  "' ignored (not supported)");
      }
    }
  }

  fs::path file_;
  SdfOptions opt_;
  std::vector<fs::path> search_;
  std::set<std::string> object_names_;
  World world_;
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> docs_;
};

}  // namespace

World loadSdfWorld(const fs::path& path, const SdfOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": world file does not exist");
  return SdfReader(path, options).read();
}

}  // namespace vantage
