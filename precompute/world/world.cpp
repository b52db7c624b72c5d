#include "vantage/precompute/world.h"

#include <algorithm>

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
  if (ext == ".yaml" || ext == ".yml") return loadSceneYaml(path);
  if (ext == ".world" || ext == ".sdf") return loadSdfWorld(path, sdf);
  throw Error(path.string() + ": unknown world format '" + ext +
              "'; use a scene .yaml (maps/FORMAT.md) or a Gazebo .world/.sdf");
}

}  // namespace vantage
