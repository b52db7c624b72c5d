#pragma once
/// @file scene_objects.h
/// Tabletop objects placed into a world for a rendered frame: the catalogue of meshes
/// (maps/objects.yaml over ../shared/data/objects) and primitives, and placement standing on a
/// container's top at (x, y) with a yaw.
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vantage/precompute/mesh.h"
#include "vantage/precompute/semantics.h"
#include "vantage/precompute/world.h"

namespace vantage {

struct CatalogObject {
  std::string name, cls;
  std::filesystem::path file;  ///< absolute; empty for a primitive
  std::string primitive;       ///< "box:LxWxH", "cylinder:RxH", "sphere:R" (metres)
  double scale = 1.0;          ///< file units → metres
  char up = 'z';               ///< the file's up axis: 'z' or 'y'
};

struct ObjectCatalog {
  std::filesystem::path source;       ///< the catalogue file
  std::filesystem::path objects_dir;  ///< where its files are
  std::vector<CatalogObject> objects;
  /// @throws Error listing the names when `name` is neither in the catalogue nor a primitive.
  CatalogObject find(const std::string& name) const;
};

/// Reads maps/objects.yaml (strict). Files are resolved against `objects_dir` lazily, so a
/// catalogue reads without the data; meshMissing errors come when an object is used.
/// @throws Error naming file and key.
ObjectCatalog loadObjectCatalog(const std::filesystem::path& yaml,
                                const std::filesystem::path& objects_dir);

/// The object's triangles in metres, Z up, standing on z = 0 and centred on its xy bounds.
/// @throws Error when the mesh file is missing or unreadable, or a primitive is malformed.
TriangleMesh objectMesh(const CatalogObject& object);

/// Where one object goes: NAME@X,Y[,YAW] (metres, radians) or NAME@#CELL[,YAW] (a container
/// cell of a bundle, resolved by the caller).
struct ObjectRequest {
  std::string name;
  bool by_cell = false;
  int64_t cell = -1;
  double x_m = 0, y_m = 0, yaw_rad = 0;
};
/// @throws Error naming the text and the expected form.
ObjectRequest parseObjectRequest(const std::string& text);

/// What was placed, for the frame's record.
struct PlacedObject {
  std::string name, cls, support;  ///< support: the world object it stands on
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0;
  size_t world_object = 0;  ///< its index in World::objects
};

/// Places objects standing on the world's surfaces. Holds a ray-casting scene of the world as it
/// was given, so placements do not stack on each other; `world` must outlive the placer, and
/// objects may be placed into that same world (they only append to it).
class ObjectPlacer {
 public:
  /// `semantics` gives the container height bands; `floor_height_m` the floor they are measured
  /// from.
  ObjectPlacer(const World& world, const Semantics& semantics, double floor_height_m);
  ~ObjectPlacer();
  /// The first surface below (x, y, from_z): its height, the world object it belongs to and
  /// whether it is horizontal. @return false when nothing is below.
  bool surfaceAt(double x_m, double y_m, double from_z, double* z_m, size_t* object,
                 bool* horizontal) const;
  /// Adds `object` to `world` standing on the first container surface below (x, y, below_z)
  /// (from above everything when below_z is NaN): a horizontal surface that is not a floor,
  /// wall or ceiling, at a height in a container class's band. Ceilings and shelf tops above
  /// it are passed through.
  /// @throws Error when nothing is under (x, y), or no surface under it is a container, naming
  ///         what is there.
  PlacedObject place(World* world, const CatalogObject& object, double x_m, double y_m,
                     double yaw_rad, double below_z = NAN) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The floor under (x, y) from the world alone (no map): the highest floor-class surface or
/// ground plane below (x, y) that is under 0.5 m, else 0.
double worldFloorHeight(const World& world, double x_m, double y_m);

}  // namespace vantage
