#pragma once
/// @file world.h
/// A world: the solid surfaces of an indoor scene in the world frame, with a semantic class per
/// object and named robot start poses. Read from the project's YAML scene format
/// (maps/FORMAT.md) or from a Gazebo SDF world.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/progress.h"
#include "vantage/precompute/mesh.h"

namespace vantage {

/// One named, classified piece of the world; its triangles are a contiguous range of World::mesh.
struct WorldObject {
  std::string name;  ///< unique within the world (generated when the source has none)
  std::string cls;   ///< semantic class: wall, floor, table, desk, ..., object:<name>
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
  Aabb bounds;  ///< of its triangles, world frame
};

/// A horizontal infinite plane (Gazebo <plane>), clipped to the world's bounds when mapped.
struct HorizontalPlane {
  std::string name;
  std::string cls = "floor";
  double z_m = 0.0;
};

/// A piece of a world left out of the map: a model or mesh that could not be loaded (as Gazebo
/// loads a world with a broken model), or an object outside the mapped region.
struct SkippedPiece {
  std::string name;    ///< the model instance or object
  std::string where;   ///< file:line that names it, or its position
  std::string reason;  ///< what is wrong and how to fix it
};

struct World {
  std::string name;
  std::string description;
  std::filesystem::path source;  ///< the file it was read from
  TriangleMesh mesh;             ///< every object's triangles, world frame
  std::vector<WorldObject> objects;
  std::vector<HorizontalPlane> planes;
  std::map<std::string, Pose2> start_poses;        ///< e.g. "A", "B", "C"
  std::vector<std::filesystem::path> input_files;  ///< everything read, for provenance hashes
  std::vector<std::string> warnings;               ///< non-fatal notes for the user (ignored parts)
  std::vector<SkippedPiece> skipped;               ///< what is not in `mesh`, and why

  /// Bounds of all triangles (planes excluded: they are infinite).
  Aabb bounds() const;
  /// Appends an object made of `mesh` transformed by T; returns its index.
  size_t addObject(std::string name, std::string cls, const TriangleMesh& mesh,
                   const Eigen::Affine3d& T);
};

/// The semantic classes of the scene format, besides "object:<name>".
const std::vector<std::string>& knownClasses();
/// Whether `cls` is a known class or "object:<name>".
bool isValidClass(const std::string& cls);

/// Options for reading worlds (the Gazebo ones; `bounds` applies to every format).
struct SdfOptions {
  /// Folders searched for model://NAME (each holds NAME/model.sdf) and for relative URIs; then
  /// GAZEBO_MODEL_PATH, GZ_SIM_RESOURCE_PATH, IGN_GAZEBO_RESOURCE_PATH, the world's ../models
  /// and models/; relative and file:// URIs also GAZEBO_RESOURCE_PATH, the world's folder and
  /// its parent. Fuel URLs are looked up in the local Fuel cache (~/.gz/fuel, GZ_FUEL_CACHE_PATH).
  std::vector<std::filesystem::path> model_path;
  /// Which geometry to read: "visual" (what a sensor sees, default) or "collision".
  std::string geometry = "visual";
  /// A model or mesh that cannot be loaded is an error, not a warning and a skipped piece.
  bool strict = false;
  /// When set, objects entirely outside are skipped (and listed); otherwise boundWorld()'s
  /// automatic region applies.
  std::optional<Aabb> bounds;
  /// Called as the world's top-level models and includes are read ("load world", 0..1).
  ProgressFn progress;
};

/// Keeps the objects of the world's main region and skips the rest (World::skipped, a warning
/// each): within `bounds` when given; otherwise the objects are clustered by their centres along
/// each axis, a gap wider than `gap_m` splitting clusters, and the cluster with the most
/// triangles is kept (a model that a saved simulation state put kilometres away is dropped).
/// @throws Error when nothing is left, naming the region and the fix.
void boundWorld(World* world, const std::optional<Aabb>& bounds, double gap_m = 100.0);

/// Reads a world; dispatches on the extension: .yaml/.yml → scene format, .world/.sdf → SDF.
/// @throws Error naming the file (and line/key where known) and the fix.
World loadWorld(const std::filesystem::path& path, const SdfOptions& sdf = {});
World loadSceneYaml(const std::filesystem::path& path);
World loadSdfWorld(const std::filesystem::path& path, const SdfOptions& options);

/// Loads every triangle of a mesh file with assimp, in the file's own frame, with Gazebo's
/// conventions: COLLADA unit and node transforms applied, up-axis ignored. Cached by path.
/// @throws Error when the file is missing or assimp cannot read it.
const TriangleMesh& loadMeshFile(const std::filesystem::path& path);

}  // namespace vantage
