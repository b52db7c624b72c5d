#pragma once
/// @file bundle_format.h
/// The bake bundle's format, owned here alone: its name and version, its file names, the manifest
/// schema (typed) and how a manifest is written, read and validated. The bake's writer
/// (precompute), the robot's reader (runtime) and `vantage info` all go through this module.
///
/// A bundle is one folder: manifest.json, the potential location map (potential.pgm/.yaml, a ROS
/// map_server pair), labels.png, containers.json, viewpoints.npy, targets.npy, strength.npy,
/// strength_fused.npy, V and Vᵀ as packed rows in .npy arrays, and PNG heatmaps.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "vantage/core/sensor_mount.h"

namespace vantage::bundle {

inline constexpr const char* kFormatName = "vantage-bundle";
/// Bumped whenever a reader of the previous version would misread a new bundle.
/// Version 2: V and Vᵀ packed (sparse.h's PackedPattern) instead of plain int32 CSR arrays.
inline constexpr int kFormatVersion = 2;

/// The file names inside a bundle folder.
namespace files {
inline constexpr const char* kManifest = "manifest.json";
inline constexpr const char* kPotentialYaml = "potential.yaml";
inline constexpr const char* kPotentialPgm = "potential.pgm";
inline constexpr const char* kLabels = "labels.png";
inline constexpr const char* kContainers = "containers.json";
inline constexpr const char* kViewpoints =
    "viewpoints.npy";                                   ///< float32 [V, 3 or 4]: x, y, yaw[, tilt]
inline constexpr const char* kTargets = "targets.npy";  ///< float32 [M, 4]: x, y, z, container id
inline constexpr const char* kStrength = "strength.npy";             ///< float32 [O, H, W]
inline constexpr const char* kStrengthFused = "strength_fused.npy";  ///< float32 [H, W]
/// V (viewpoints × cells) and Vᵀ (cells × viewpoints) packed (sparse.h's PackedPattern): each row's
/// byte offset, and the packed rows.
inline constexpr const char* kVOffsets = "visibility_offsets.npy";     ///< int64 [V + 1]
inline constexpr const char* kVRows = "visibility_rows.npy";           ///< uint8 [bytes]
inline constexpr const char* kVtOffsets = "visibility_t_offsets.npy";  ///< int64 [M + 1]
inline constexpr const char* kVtRows = "visibility_t_rows.npy";        ///< uint8 [bytes]
inline constexpr const char* kHeatmapFused = "heatmap_fused.png";
/// The heatmap of orientation o: heatmap_oNN_yawDDD[_tiltT].png.
std::string heatmap(int orientation, int yaw_deg, bool tilted, int tilt_deg);
}  // namespace files

/// An input file and its SHA-256 (lowercase hex).
struct InputFile {
  std::string path, sha256;
};

/// Who made a bundle from what; the caller (command line, Python, a benchmark) fills it.
struct Provenance {
  std::string tool_version;          ///< the vantage version
  std::vector<std::string> command;  ///< the command line (or the calling program)
  std::string created_utc;           ///< ISO 8601
  InputFile map;                     ///< the 3D map baked (its hash binds the bundle to it)
  std::string map_tree_type;         ///< the OctoMap tree id (OcTree, ColorOcTree, ...)
  InputFile semantics;
};

/// Provenance for a bake of `map` with `semantics`: hashes both files, stamps the time.
/// @throws Error when a file cannot be read.
Provenance provenanceFor(const std::filesystem::path& map, const std::filesystem::path& semantics,
                         std::vector<std::string> command, std::string tool_version);

/// A 2D grid: cell (u, v) covers origin + [u, u + 1) × [v, v + 1) cells of `cell_m`.
struct GridRecord {
  int32_t width = 0, height = 0;
  double cell_m = 0, origin_x_m = 0, origin_y_m = 0;
};

struct Sizes {
  int64_t positions = 0, orientations = 0, viewpoints = 0, targets = 0, containers = 0;
  int64_t visibility_nnz = 0;
  double total_area_m2 = 0;
  GridRecord viewpoint_grid;  ///< viewpoint positions (the travel-time grid)
  GridRecord potential_map;   ///< the potential location map, at the map resolution
};

struct VisibilityRecord {
  std::string backend, device;
  int32_t tiles = 0;
  int64_t rays = 0, pairs_in_range = 0;
  double seconds = 0;
};

/// manifest.json, typed.
struct Manifest {
  Provenance provenance;
  double map_resolution_m = 0;
  std::array<double, 3> map_grid_origin_m{};
  std::array<int32_t, 3> map_grid_size{};
  /// The bake options as a JSON object (precompute writes them; the format does not fix them).
  std::string options_json = "{}";
  /// The coverage ceiling (precompute's CoverageReport) as a JSON object; "{}" in bundles baked
  /// before it existed.
  std::string coverage_json = "{}";
  /// Read from options.object: the object the containers were chosen for ("" = all).
  std::string object;
  /// Read from options.robot: the robot profile the bake's camera came from ("" = none).
  std::string robot;
  /// Read from options.camera, camera_height_m, camera_pitch_down_deg, tilts_deg and
  /// floor_height_m: the camera the bake assumed (what the runtime's observation must use).
  CameraMount camera;
  Sizes sizes;
  std::map<std::string, double> timings_s;  ///< per bake phase
  double floor_height_m = 0;
  int32_t yaws = 1;  ///< options.yaws: orientations = yaws × tilts, yaw k = 2πk / yaws
  VisibilityRecord visibility;
  std::vector<std::string> heatmaps;
  std::map<std::string, std::string> files_sha256;  ///< every other file of the folder
};

/// The manifest as JSON text (2-space indented), as written to manifest.json.
std::string toJson(const Manifest& m);

/// Reads and validates `dir`/manifest.json: the format name and version, and every section and
/// field the readers use, with their types.
/// @throws Error naming the folder and what is wrong, with the fix (re-run vantage bake).
Manifest readManifest(const std::filesystem::path& dir);

/// Checks what the manifest derives from other fields against them (a careful forger keeps the
/// seal): the total area is sizes.targets × r², the viewpoint stride a whole multiple of r, the
/// potential map no coarser than the stride, the floor within the map's heights, the
/// orientations options.yaws × tilts. Run after the hashes are checked (an edit by hand is then
/// "manifest.json was modified", not one of these).
/// @throws Error naming the field, with the fix (re-run vantage bake).
void checkDerived(const std::filesystem::path& dir, const Manifest& m);

/// The files that are missing or differ from their hash ("x is missing", "y was modified").
std::vector<std::string> damagedFiles(const std::filesystem::path& dir, const Manifest& m);

/// Checks `dir`/containers.json against the manifest: an object whose "containers" list holds
/// sizes.containers records with distinct ids 1..containers, finite areas and heights, and target
/// ranges [first_target, first_target + cells) inside sizes.targets, areas that are their cells ×
/// r² and add up to sizes.total_area_m2. With `targets` (sizes.targets rows of x, y, z, id, the
/// ids checked already), each cell lies inside its container's outline (within 1.5 r).
/// @return each container's class by id − 1 ("" where the record has none).
/// @throws Error naming the file, the record and what is wrong.
std::vector<std::string> checkContainers(const std::filesystem::path& dir, const Manifest& m,
                                         const float* targets = nullptr);

/// Whether `dir` holds a vantage bundle's manifest (so a bake may replace it).
bool isBundle(const std::filesystem::path& dir);

}  // namespace vantage::bundle
