// Gazebo SDF worlds as they are shipped, classic and gz-sim (SDF 1.4–1.10): <model>/<include>
// trees, model://, file://, relative and Fuel URIs resolved the way Gazebo does, <pose
// relative_to>/<frame>, quaternion and degree poses, nested models, <scale>, and
// box/cylinder/sphere/plane/mesh geometry. A broken model is skipped with a warning, as Gazebo
// loads such a world; SdfOptions::strict refuses it. Conventions: shared/data/SOURCES.md.
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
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

std::vector<fs::path> splitPathList(const char* env) {
  std::vector<fs::path> out;
  if (!env) return out;
  std::stringstream ss(env);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.emplace_back(item);
  return out;
}

/// %20 and the like in a URL path.
std::string urlDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

/// "Ground Plane", "ground_plane", "groundplane" → "groundplane".
std::string fuelKey(const std::string& name) {
  std::string k;
  for (char c : lower(name))
    if (std::isalnum(static_cast<unsigned char>(c))) k += c;
  return k;
}

/// A Fuel URL split: https://fuel.gazebosim.org/1.0/OWNER/models/NAME[/VERSION|tip][/files/REST].
struct FuelUri {
  std::string host, owner, name, version, rest;
};
std::optional<FuelUri> parseFuel(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return std::nullopt;
  const std::string s = lower(uri.substr(0, scheme));
  if (s != "http" && s != "https") return std::nullopt;
  std::vector<std::string> parts;
  std::stringstream ss(uri.substr(scheme + 3));
  std::string item;
  while (std::getline(ss, item, '/'))
    if (!item.empty()) parts.push_back(urlDecode(item));
  FuelUri f;
  if (parts.empty()) return std::nullopt;
  f.host = parts[0];
  const auto models = std::find(parts.begin(), parts.end(), "models");
  if (models == parts.end() || models == parts.begin() || models + 1 == parts.end()) return f;
  f.owner = *(models - 1);
  f.name = *(models + 1);
  auto it = models + 2;
  if (it != parts.end() && *it != "files") f.version = *it++;
  if (it != parts.end() && *it == "files") ++it;
  for (; it != parts.end(); ++it) f.rest += (f.rest.empty() ? "" : "/") + *it;
  return f;
}

/// One frame of a scope (the world, or a model): a link, a nested model or include, a <frame>,
/// a joint; its pose as written and what it is relative to.
struct FrameEntry {
  std::string kind;  ///< "link", "model", "frame", "joint"
  const XMLElement* element = nullptr;
  Eigen::Affine3d raw = Eigen::Affine3d::Identity();
  std::string relative_to;  ///< empty: the scope's default for its kind
  bool resolving = false, resolved = false;
  Eigen::Affine3d in_scope = Eigen::Affine3d::Identity();  ///< pose in the scope's frame
};

class SdfReader {
 public:
  SdfReader(fs::path file, const SdfOptions& options) : file_(std::move(file)), opt_(options) {
    const fs::path dir = fs::absolute(file_).parent_path();
    // model://NAME: Gazebo classic's GAZEBO_MODEL_PATH, gz-sim's GZ_SIM_RESOURCE_PATH (and its
    // Ignition-era name), and the folders a world's package keeps its models in.
    model_roots_ = opt_.model_path;
    for (const char* env :
         {"GAZEBO_MODEL_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH"})
      for (const auto& p : splitPathList(std::getenv(env))) model_roots_.push_back(p);
    model_roots_.push_back(dir.parent_path() / "models");
    model_roots_.push_back(dir / "models");
    // file:// and relative paths: the same roots, GAZEBO_RESOURCE_PATH, the world's folder and
    // its parent (packages write file://models/NAME/meshes/x.dae from the package root).
    file_roots_ = model_roots_;
    for (const auto& p : splitPathList(std::getenv("GAZEBO_RESOURCE_PATH")))
      file_roots_.push_back(p);
    file_roots_.push_back(dir);
    file_roots_.push_back(dir.parent_path());
    // Fuel's local cache (gz fuel download, or a gz-sim run that was online).
    if (const char* c = std::getenv("GZ_FUEL_CACHE_PATH")) fuel_roots_.emplace_back(c);
    if (const char* c = std::getenv("IGN_FUEL_CACHE_PATH")) fuel_roots_.emplace_back(c);
    if (const char* home = std::getenv("HOME")) {
      fuel_roots_.push_back(fs::path(home) / ".gz/fuel");
      fuel_roots_.push_back(fs::path(home) / ".ignition/fuel");
    }
    if (opt_.geometry != "visual" && opt_.geometry != "collision")
      throw Error("geometry must be 'visual' or 'collision', not '" + opt_.geometry + "'",
                  {"geometry"});
  }

  World read() {
    world_.source = file_;
    world_.input_files.push_back(file_);
    tinyxml2::XMLDocument doc;
    parse(file_, &doc);
    const XMLElement* sdf = doc.FirstChildElement("sdf");
    if (!sdf) {
      if (doc.FirstChildElement("robot"))
        throw Error(file_.string() +
                    ": is a URDF robot, not an SDF world; URDF is out of scope (give the world "
                    "the robot drives in)");
      throw Error(file_.string() + ": not an SDF file (no <sdf> root element)");
    }
    const XMLElement* w = sdf->FirstChildElement("world");
    if (!w) throw Error(file_.string() + ": SDF file has no <world>; give a world, not a model");
    world_.name = w->Attribute("name") ? w->Attribute("name") : file_.stem().string();
    if (world_.name == "default") world_.name = file_.stem().string();
    const fs::path dir = fs::absolute(file_).parent_path();
    Scope scope{file_, dir, "", true, {}};
    collectFrames(w, &scope);
    size_t elements = 0, done = 0;
    for (const XMLElement* e = w->FirstChildElement(); e; e = e->NextSiblingElement()) ++elements;
    for (const XMLElement* e = w->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (opt_.progress && ++done % 1000 == 0)
        opt_.progress("load world", static_cast<double>(done) / static_cast<double>(elements));
      const std::string tag = e->Name();
      if (tag == "model") {
        model(e, placed(&scope, e), dir, file_, "");
      } else if (tag == "include") {
        include(e, placed(&scope, e), file_, "");
      } else if (tag == "actor") {
        world_.warnings.push_back(where(file_, e) + ": <actor> '" + attr(e, "name") +
                                  "' ignored (animated, not part of a static map)");
      }
    }
    if (world_.objects.empty()) {
      if (!world_.skipped.empty()) {
        std::string first;
        for (size_t i = 0; i < world_.skipped.size() && i < 3; ++i)
          first += (i ? "; " : "") + world_.skipped[i].where + ": " + world_.skipped[i].reason;
        throw Error(file_.string() + ": every model of the world was skipped (" +
                        std::to_string(world_.skipped.size()) + "), nothing is left to map: " +
                        first + "; fix the model path (model_path) and run again",
                    {"model_path"});
      }
      throw Error(file_.string() + ": the world has no geometry" +
                  (world_.planes.empty() ? "" : " besides its ground plane"));
    }
    return std::move(world_);
  }

 private:
  /// The frames of one scope, resolved on demand (SDF 1.7 pose frame semantics).
  struct Scope {
    fs::path file, dir;  ///< the file it is written in, the folder of its model
    std::string name;    ///< the model's scoped name ("" for the world)
    bool world = false;
    std::map<std::string, FrameEntry> frames;
    std::map<std::string, std::unique_ptr<Scope>> nested;  ///< nested models' scopes, on demand
    std::map<std::string, Eigen::Affine3d> scoped;         ///< "model::frame" poses resolved
  };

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

  /// A problem Gazebo would load the world despite: a warning and a skipped piece, or an error
  /// under strict.
  void skip(const std::string& at, const std::string& name, const std::string& reason) {
    if (opt_.strict)
      throw Error(at + ": " + reason + " (strict: warnings are errors; without it, '" + name +
                      "' would be skipped)",
                  {"strict"});
    world_.warnings.push_back(at + ": " + reason + "; '" + name + "' skipped");
    world_.skipped.push_back({name, at, reason});
  }
  void warn(const std::string& text) {
    if (opt_.strict) throw Error(text + " (strict: warnings are errors)", {"strict"});
    world_.warnings.push_back(text);
  }

  void parse(const fs::path& f, tinyxml2::XMLDocument* doc) {
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) throw Error(f.string() + ": is not a regular file");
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

  /// The n numbers of element e (a child that must exist: `owner` names where it is missing).
  std::vector<double> numbers(const fs::path& f, const XMLElement* owner, const char* child,
                              size_t n) const {
    const XMLElement* e = owner->FirstChildElement(child);
    if (!e)
      throw Error(where(f, owner) + ": <" + owner->Name() + "> without <" + child + ">; give its " +
                  child);
    return numbers(f, e, n);
  }
  std::vector<double> numbers(const fs::path& f, const XMLElement* e, size_t n) const {
    std::vector<double> v;
    std::stringstream ss(e->GetText() ? e->GetText() : "");
    double x;
    while (ss >> x) v.push_back(x);
    if (v.size() != n || !ss.eof() ||
        !std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); }))
      throw Error(where(f, e) + ": <" + e->Name() + "> needs " + std::to_string(n) +
                  " finite numbers, got '" + trim(e->GetText() ? e->GetText() : "") + "'");
    return v;
  }
  double positive(const fs::path& f, const XMLElement* owner, const char* child) const {
    const double v = numbers(f, owner, child, 1)[0];
    if (!(v > 0))
      throw Error(where(f, owner->FirstChildElement(child)) + ": <" + owner->Name() + "><" + child +
                  "> must be > 0, got " + std::to_string(v));
    return v;
  }

  /// The pose written in e's <pose> child (identity when absent): x y z roll pitch yaw in radians,
  /// degrees="true", or rotation_format="quat_xyzw" (x y z qx qy qz qw).
  Eigen::Affine3d pose(const fs::path& f, const XMLElement* e) const {
    const XMLElement* p = e->FirstChildElement("pose");
    // An empty <pose relative_to=…/> is SDF's default pose, 0 0 0 0 0 0.
    if (!p || trim(p->GetText() ? p->GetText() : "").empty()) return Eigen::Affine3d::Identity();
    const std::string format = attr(p, "rotation_format");
    if (format == "quat_xyzw") {
      const auto v = numbers(f, p, 7);
      Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (q.norm() < 1e-9) throw Error(where(f, p) + ": <pose> quaternion is zero");
      q.normalize();
      Eigen::Affine3d T = Eigen::Affine3d::Identity();
      T.linear() = q.toRotationMatrix();
      T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      return T;
    }
    if (!format.empty() && format != "euler_rpy")
      throw Error(where(f, p) + ": <pose rotation_format='" + format +
                  "'> is not SDF; use euler_rpy or quat_xyzw");
    auto v = numbers(f, p, 6);
    const std::string deg = lower(attr(p, "degrees"));
    if (deg == "true" || deg == "1")
      for (int i = 3; i < 6; ++i) v[i] *= M_PI / 180.0;
    return Eigen::Affine3d(poseToTransform(Pose6{v[0], v[1], v[2], v[3], v[4], v[5]}));
  }
  /// The frame e's pose is written relative to ("" when none is named).
  static std::string relativeTo(const XMLElement* e) {
    const XMLElement* p = e->FirstChildElement("pose");
    if (!p) return "";
    const std::string r = attr(p, "relative_to");
    return r.empty() ? attr(p, "frame") : r;
  }

  /// Element e's pose in its scope's frame: as written, or relative to the frame it names.
  Eigen::Affine3d placed(Scope* s, const XMLElement* e) {
    const std::string rel = relativeTo(e);
    if (rel.empty()) return pose(s->file, e);
    return resolve(s, rel, e) * pose(s->file, e);
  }

  /// Fills a scope's frame table from element `parent` (a <world> or a <model>).
  void collectFrames(const XMLElement* parent, Scope* s) {
    for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag != "link" && tag != "model" && tag != "frame" && tag != "joint" && tag != "include")
        continue;
      if (s->world && (tag == "link" || tag == "joint")) continue;
      std::string name = tag == "include" ? childText(e, "name") : attr(e, "name");
      if (name.empty()) continue;  // an include without <name>: resolved by its model's pose
      FrameEntry f;
      f.kind = tag == "include" ? "model" : tag;
      f.element = e;
      f.relative_to = relativeTo(e);
      if (tag == "frame" && f.relative_to.empty()) f.relative_to = attr(e, "attached_to");
      if (tag == "joint" && f.relative_to.empty()) f.relative_to = childText(e, "child");
      s->frames.emplace(name, f);
    }
  }

  /// The pose of frame `name` in scope s's frame (s's model frame, or the world).
  const Eigen::Affine3d& resolve(Scope* s, const std::string& name, const XMLElement* at) {
    static const Eigen::Affine3d identity = Eigen::Affine3d::Identity();
    if (name == "__model__" && !s->world) return identity;
    if (name == "world" && s->world) return identity;
    auto it = s->frames.find(name);
    if (it == s->frames.end()) {
      std::string list;
      for (const auto& [n, _] : s->frames) list += (list.empty() ? "" : ", ") + n;
      if (!s->world) list += std::string(list.empty() ? "" : ", ") + "__model__";
      // "child::frame": a frame of a nested model, in that model's scope.
      const auto scoped = name.find("::");
      if (scoped != std::string::npos) {
        const std::string head = name.substr(0, scoped), rest = name.substr(scoped + 2);
        const auto h = s->frames.find(head);
        if (h != s->frames.end() && std::string(h->second.element->Name()) == "model") {
          if (const auto done = s->scoped.find(name); done != s->scoped.end()) return done->second;
          auto& child = s->nested[head];
          if (!child) {
            child = std::make_unique<Scope>();
            child->file = s->file;
            child->dir = s->dir;
            child->name = s->name.empty() ? head : s->name + "::" + head;
            collectFrames(h->second.element, child.get());
          }
          const Eigen::Affine3d T = resolve(s, head, at) * resolve(child.get(), rest, at);
          return s->scoped[name] = T;
        }
        if (h != s->frames.end())
          throw Error(where(s->file, at) + ": frame '" + name + "' names a frame inside '" + head +
                      "', an <include>; only nested <model>s' frames can be named");
      }
      throw Error(where(s->file, at) + ": no frame '" + name + "' in " +
                  (s->world ? "the world" : "model '" + s->name + "'") +
                  " (frames: " + (list.empty() ? "none" : list) + ")");
    }
    FrameEntry& f = it->second;
    if (f.resolved) return f.in_scope;
    if (f.resolving)
      throw Error(where(s->file, f.element) + ": the poses of frame '" + name +
                  "' are relative to each other in a cycle");
    f.resolving = true;
    f.raw = pose(s->file, f.element);
    const std::string rel =
        f.relative_to.empty() ? (s->world ? "world" : "__model__") : f.relative_to;
    if (rel == name)
      throw Error(where(s->file, f.element) + ": frame '" + name + "' is relative to itself");
    f.in_scope = resolve(s, rel, f.element) * f.raw;
    f.resolving = false;
    f.resolved = true;
    return f.in_scope;
  }

  /// Folder of model NAME on the model roots, or empty.
  fs::path findModel(const std::string& name) const {
    std::error_code ec;
    for (const auto& dir : model_roots_)
      if (fs::is_directory(dir / name, ec)) return dir / name;
    return {};
  }

  static std::string rootList(const std::vector<fs::path>& roots) {
    std::string s;
    for (const auto& d : roots) s += (s.empty() ? "" : ", ") + d.string();
    return s;
  }

  /// `p` under `root`; with ignore_case, also a path differing from it only in letter case
  /// (*case_note says which).
  static fs::path existing(const fs::path& root, const fs::path& p, bool ignore_case,
                           std::string* case_note) {
    std::error_code ec;
    if (fs::exists(root / p, ec)) return root / p;
    if (!ignore_case || !fs::is_directory(root, ec)) return {};
    fs::path at = root;
    for (const auto& part : p) {
      if (part == "." || part.empty()) continue;
      if (fs::exists(at / part, ec)) {
        at /= part;
        continue;
      }
      if (part == ".." || !fs::is_directory(at, ec)) return {};
      fs::path match;
      for (const auto& e : fs::directory_iterator(at, ec))
        if (lower(e.path().filename().string()) == lower(part.string())) {
          match = e.path();
          break;
        }
      if (match.empty()) return {};
      at = match;
    }
    if (case_note) *case_note = at.string();
    return at;
  }

  /// The first root holding `p` exactly; else the first holding it up to letter case.
  static fs::path firstExisting(const std::vector<fs::path>& roots, const fs::path& p,
                                std::string* case_note) {
    for (bool ignore_case : {false, true})
      for (const auto& root : roots) {
        const fs::path hit = existing(root, p, ignore_case, case_note);
        if (!hit.empty()) return hit;
      }
    return {};
  }

  enum class Lookup { kModel, kFile };

  /// Resolves a URI: model://NAME/rest on the model roots; file://, relative paths in `base`
  /// (the model's folder) then the file roots; absolute paths as they are; Fuel URLs in the
  /// local Fuel cache. @return empty with *why set when it cannot be found.
  fs::path resolveUri(const std::string& uri, const fs::path& base, Lookup kind, std::string* why,
                      std::string* case_note) const {
    if (uri.rfind("model://", 0) == 0) {
      const std::string rest = uri.substr(8);
      const auto slash = rest.find('/');
      const std::string name = rest.substr(0, slash);
      const fs::path sub =
          slash == std::string::npos ? fs::path() : fs::path(rest.substr(slash + 1));
      const fs::path hit = firstExisting(model_roots_, fs::path(name) / sub, case_note);
      if (!hit.empty()) return hit;
      *why = "cannot resolve '" + uri + "': no folder '" + name + "' in any model root (" +
             rootList(model_roots_) +
             "); add its parent folder to model_path, GAZEBO_MODEL_PATH or GZ_SIM_RESOURCE_PATH";
      return {};
    }
    if (const auto fuel = parseFuel(uri)) return resolveFuel(uri, *fuel, why, case_note);
    fs::path p = uri.rfind("file://", 0) == 0 ? fs::path(uri.substr(7)) : fs::path(uri);
    if (p.is_absolute()) {
      const fs::path hit = firstExisting({p.root_path()}, p.relative_path(), case_note);
      if (!hit.empty()) return hit;
      *why = "'" + uri + "' does not exist";
      return {};
    }
    std::vector<fs::path> roots{base};
    if (kind == Lookup::kModel) roots.insert(roots.end(), model_roots_.begin(), model_roots_.end());
    roots.insert(roots.end(), file_roots_.begin(), file_roots_.end());
    const fs::path hit = firstExisting(roots, p, case_note);
    if (!hit.empty()) return hit;
    *why = "cannot resolve '" + uri + "' in any of " + rootList(roots) +
           "; add the folder it is relative to to model_path or GAZEBO_RESOURCE_PATH";
    return {};
  }

  fs::path resolveFuel(const std::string& uri, const FuelUri& f, std::string* why,
                       std::string* case_note) const {
    std::error_code ec;
    if (!f.name.empty())
      for (const auto& root : fuel_roots_) {
        // The cache keeps HOST/OWNER/models/NAME/VERSION/, names in lower case.
        const fs::path dir = root / lower(f.host) / lower(f.owner) / "models" / lower(f.name);
        if (!fs::is_directory(dir, ec)) continue;
        fs::path best;
        long best_version = -1;
        for (const auto& e : fs::directory_iterator(dir, ec)) {
          const std::string v = e.path().filename().string();
          if (v.empty() || v.size() > 9 ||
              !std::all_of(v.begin(), v.end(), [](unsigned char c) { return std::isdigit(c); }))
            continue;
          if ((f.version.empty() || f.version == "tip" || f.version == v) &&
              std::stol(v) > best_version) {
            best_version = std::stol(v);
            best = e.path();
          }
        }
        if (best.empty()) continue;
        if (f.rest.empty()) return best;
        const fs::path hit = firstExisting({best}, f.rest, case_note);
        if (!hit.empty()) return hit;
      }
    *why = "'" + uri +
           "' is a Fuel model, not available offline; download it (gz fuel download -u '" + uri +
           "') into the Fuel cache (" + rootList(fuel_roots_) +
           "), or put its model folder on model_path or GZ_SIM_RESOURCE_PATH and write "
           "model://" +
           (f.name.empty() ? std::string("NAME") : f.name);
    return {};
  }

  /// Whether a Fuel URI is one of the standard pieces gz-sim's empty worlds include.
  static std::string standardFuel(const std::string& uri) {
    const auto f = parseFuel(uri);
    if (!f || f->name.empty() || !f->rest.empty()) return "";
    const std::string k = fuelKey(f->name);
    if (k == "groundplane") return "ground_plane";
    if (k == "sun") return "sun";
    return "";
  }

  /// The SDF file a model folder's model.config names: of several <sdf version=...> entries the
  /// newest one that exists (`sdf_file` unchanged when none does).
  /// @return false, with why, when model.config cannot be parsed.
  bool configuredSdf(const fs::path& dir, fs::path* sdf_file, std::string* broken) {
    std::error_code ec;
    tinyxml2::XMLDocument cfg;
    try {
      parse(dir / "model.config", &cfg);
    } catch (const Error& e) {
      *broken = e.what();
      return false;
    }
    double best = -1;
    if (const XMLElement* m = cfg.FirstChildElement("model"))
      for (const XMLElement* s = m->FirstChildElement("sdf"); s; s = s->NextSiblingElement("sdf")) {
        if (!s->GetText() || !fs::exists(dir / trim(s->GetText()), ec)) continue;
        const double version = s->DoubleAttribute("version", 0.0);
        if (version > best) {
          best = version;
          *sdf_file = dir / trim(s->GetText());
        }
      }
    return true;
  }

  void include(const XMLElement* inc, const Eigen::Affine3d& T, const fs::path& f,
               const std::string& scope) {
    const std::string uri = childText(inc, "uri");
    if (uri.empty()) throw Error(where(f, inc) + ": <include> without <uri>");
    const std::string instance = childText(inc, "name");
    const std::string standard = standardFuel(uri);
    const bool builtin_plane = standard == "ground_plane" ||
                               (uri == "model://ground_plane" && findModel("ground_plane").empty());
    if (uri == "model://sun" || standard == "sun") return;  // a light
    if (builtin_plane) {
      // Gazebo ships this model; it is the plane z = 0 of its frame.
      world_.planes.push_back(
          {instance.empty() ? "ground_plane" : instance, "floor", T.translation().z()});
      if (standard.empty())
        world_.warnings.push_back(where(f, inc) +
                                  ": model://ground_plane not in the model path; using Gazebo's "
                                  "built-in ground plane (z = " +
                                  std::to_string(T.translation().z()) + " m)");
      return;
    }
    const std::string label = instance.empty() ? uri : instance;
    if (!attr(inc, "placement_frame").empty() || inc->FirstChildElement("placement_frame"))
      warn(where(f, inc) + ": placement_frame of '" + label +
           "' ignored; its <pose> places the model frame");
    std::string why, case_note;
    const fs::path dir =
        resolveUri(uri, fs::absolute(f).parent_path(), Lookup::kModel, &why, &case_note);
    if (dir.empty()) return skip(where(f, inc), label, why);
    if (!case_note.empty())
      warn(where(f, inc) + ": '" + uri + "' matched '" + case_note +
           "' only when letter case is ignored (Gazebo on Linux would not find it)");
    std::error_code ec;
    fs::path sdf_file = fs::is_directory(dir, ec) ? dir / "model.sdf" : dir;
    const fs::path model_dir = fs::is_directory(dir, ec) ? dir : dir.parent_path();
    bool urdf = lower(sdf_file.extension().string()) == ".urdf";
    if (fs::is_directory(dir, ec) && fs::exists(dir / "model.config", ec)) {
      std::string broken;
      if (!configuredSdf(dir, &sdf_file, &broken))
        return skip(where(f, inc), label, "broken model: " + broken);
      urdf = lower(sdf_file.extension().string()) == ".urdf";
    }
    if (urdf)
      return skip(where(f, inc), label,
                  "model '" + uri + "' is URDF (" + sdf_file.string() +
                      "); URDF-in-SDF is out of scope: convert it with gz sdf -p");
    if (!fs::exists(sdf_file, ec))
      return skip(where(f, inc), label, "model '" + uri + "' has no " + sdf_file.string());
    const fs::path key = fs::weakly_canonical(sdf_file, ec);
    if (std::find(include_stack_.begin(), include_stack_.end(), key) != include_stack_.end()) {
      std::string cycle;
      for (const auto& p : include_stack_) cycle += p.filename().string() + " → ";
      throw Error(where(f, inc) + ": <include> of '" + uri + "' is recursive (" + cycle +
                  key.filename().string() + ")");
    }
    if (include_stack_.size() >= 64)
      throw Error(where(f, inc) + ": <include>s nested more than 64 deep");
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    try {
      parse(sdf_file, doc.get());
    } catch (const Error& e) {
      return skip(where(f, inc), label, std::string("broken model: ") + e.what());
    }
    const XMLElement* sdf = doc->FirstChildElement("sdf");
    if (!sdf && doc->FirstChildElement("robot"))
      return skip(
          where(f, inc), label,
          sdf_file.string() + " is URDF; URDF-in-SDF is out of scope: convert it with gz sdf -p");
    const XMLElement* m = sdf ? sdf->FirstChildElement("model") : nullptr;
    if (!m) return skip(where(f, inc), label, sdf_file.string() + ": no <sdf><model> element");
    // An <include>'s <pose> replaces the included model's own pose.
    const bool has_pose = inc->FirstChildElement("pose") != nullptr;
    const std::string name = !instance.empty() ? instance : attr(m, "name");
    include_stack_.push_back(key);
    model(m, has_pose ? T : Eigen::Affine3d(T * pose(sdf_file, m)), model_dir, sdf_file,
          scope.empty() ? name : scope + "::" + name);
    include_stack_.pop_back();
    docs_.push_back(std::move(doc));
  }

  /// A model whose frame is at T (world frame); its children posed by the SDF frame rules.
  void model(const XMLElement* m, const Eigen::Affine3d& T, const fs::path& dir, const fs::path& f,
             std::string scope) {
    const std::string name = attr(m, "name");
    if (scope.empty()) scope = name;
    if (++depth_ > 64) throw Error(where(f, m) + ": models nested more than 64 deep");
    const std::string cls = guessClass(scope + " " + name);
    Scope s{f, dir, scope, false, {}};
    collectFrames(m, &s);
    for (const XMLElement* e = m->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "link") {
        const Eigen::Affine3d T_link = T * placed(&s, e);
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
          // A visual's pose is relative to its link unless it names a frame of the model.
          const std::string rel = relativeTo(g);
          const Eigen::Affine3d T_geom =
              rel.empty() ? Eigen::Affine3d(T_link * pose(f, g))
                          : Eigen::Affine3d(T * resolve(&s, rel, g) * pose(f, g));
          geometry(geom, T_geom, dir, f, object_name, cls);
        }
      } else if (tag == "model") {
        model(e, T * placed(&s, e), dir, f, scope + "::" + attr(e, "name"));
      } else if (tag == "include") {
        include(e, T * placed(&s, e), f, scope);
      }
    }
    --depth_;
  }

  void geometry(const XMLElement* geom, const Eigen::Affine3d& T, const fs::path& dir,
                const fs::path& f, const std::string& name, const std::string& cls) {
    for (const XMLElement* g = geom->FirstChildElement(); g; g = g->NextSiblingElement()) {
      const std::string kind = g->Name();
      if (kind == "box") {
        const auto s = numbers(f, g, "size", 3);
        if (!(s[0] > 0 && s[1] > 0 && s[2] > 0))
          throw Error(where(f, g) + ": <box><size> must be > 0 in x, y and z");
        world_.addObject(name, cls, makeBox(Eigen::Vector3d(s[0], s[1], s[2])), T);
      } else if (kind == "cylinder") {
        const double r = positive(f, g, "radius");
        const double l = positive(f, g, "length");
        world_.addObject(name, cls, makeCylinder(r, l), T);
      } else if (kind == "sphere") {
        world_.addObject(name, cls, makeSphere(positive(f, g, "radius")), T);
      } else if (kind == "plane") {
        Eigen::Vector3d n(0, 0, 1);
        if (g->FirstChildElement("normal")) {
          const auto v = numbers(f, g, "normal", 3);
          n = Eigen::Vector3d(v[0], v[1], v[2]);
          if (n.norm() < 1e-9) throw Error(where(f, g) + ": <plane><normal> is zero");
        }
        n = T.linear() * n;
        if (std::abs(n.normalized().z()) < 0.999)
          throw Error(where(f, g) + ": only horizontal <plane>s are supported");
        world_.planes.push_back({name, "floor", T.translation().z()});
      } else if (kind == "mesh") {
        const std::string uri = childText(g, "uri");
        if (uri.empty()) throw Error(where(f, g) + ": <mesh> without <uri>");
        Eigen::Vector3d scale(1, 1, 1);
        if (g->FirstChildElement("scale")) {
          const auto v = numbers(f, g, "scale", 3);
          if (v[0] == 0 || v[1] == 0 || v[2] == 0)
            throw Error(where(f, g->FirstChildElement("scale")) +
                        ": <mesh><scale> of 0 flattens the mesh; give non-zero factors");
          scale = Eigen::Vector3d(v[0], v[1], v[2]);
        }
        std::string why, case_note;
        const fs::path p = resolveUri(uri, dir, Lookup::kFile, &why, &case_note);
        const std::string at = where(f, g->FirstChildElement("uri"));
        if (p.empty()) {
          skip(at, name, "mesh " + why);
          continue;
        }
        if (!case_note.empty())
          warn(at + ": mesh '" + uri + "' matched '" + case_note +
               "' only when letter case is ignored (Gazebo on Linux would not find it)");
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) {
          skip(at, name, "mesh '" + uri + "' (" + p.string() + ") is not a file");
          continue;
        }
        const TriangleMesh* mesh = nullptr;
        try {
          mesh = &loadMeshFile(p);
        } catch (const Error& e) {
          skip(at, name, e.what());
          continue;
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
  std::vector<fs::path> model_roots_, file_roots_, fuel_roots_;
  std::set<std::string> object_names_;
  std::vector<fs::path> include_stack_;
  int depth_ = 0;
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
