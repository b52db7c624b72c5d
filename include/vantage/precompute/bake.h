#pragma once
/// @file bake.h
/// The offline bake (paper §3–4): container surfaces from a 3D map, the potential location map,
/// viewpoints, which container cells each viewpoint sees (the sparse matrix V), and the
/// viewpoint-strength tensors. Every default lives in BakeOptions; units are in the names.

#include <cmath>
#include <cstdint>
#include <limits>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "vantage/densebake/problem.h"
#include "vantage/kernels/camera.h"
#include "vantage/sparse.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

/// Rules of one container class (paper §3: height from the ground, area, clearance).
struct ContainerClass {
  std::string name;
  double min_height_m = 0.6, max_height_m = 0.9;  ///< top-face height band (world z)
  double min_area_m2 = 0.1, max_area_m2 = 10.0;
};

/// A container given by hand (the paper's association was partly manual): a polygon at a height.
struct HandContainer {
  std::string name, cls;
  double height_m = 0.75;
  std::vector<std::array<double, 2>> polygon;  ///< x, y (m), ≥ 3 vertices
};

/// semantics.yaml: container classes, which containers each object is found on, hand containers.
struct Semantics {
  std::vector<ContainerClass> classes;                    ///< in file order (first match wins)
  std::map<std::string, std::vector<std::string>> objects;  ///< object → container classes
  std::vector<HandContainer> hand_containers;
  double clearance_m = 0.30;          ///< free space needed above a surface cell
  double max_object_height_m = 0.25;  ///< objects up to this tall standing on a surface do not
                                      ///< hide its cells
  /// @param[out] error what is wrong. @return whether the semantics are consistent.
  bool isValid(std::string* error) const;
};

struct BakeOptions {
  kernels::PinholeCamera camera;          ///< Kinect v1 defaults
  /// Height of the floor in the map frame; every other height (container bands, the obstacle
  /// band, the camera) is measured from it. NaN: bake() detects it (detectFloorHeight); the
  /// stages called on their own take NaN as 0.
  double floor_height_m = std::numeric_limits<double>::quiet_NaN();
  double camera_height_m = 1.0;           ///< optical centre above the floor
  double camera_pitch_down_deg = 20.0;
  std::vector<double> tilts_deg{0.0};     ///< extra tilt settings added to the pitch (pan/tilt unit)
  int yaws = 8;                           ///< K orientations, yaw_k = 2π k / K
  double viewpoint_stride_m = 0.10;       ///< viewpoint grid spacing, a multiple of the map's r
  double robot_radius_m = 0.20;
  double obstacle_min_height_m = 0.10;    ///< the 2D map's obstacle band above the floor
  double obstacle_max_height_m = 1.80;
  bool unknown_occludes = true;           ///< unknown space blocks the view (else counts as free)
  /// A top face is seen only from at least this far above its plane (angle between the viewing
  /// ray and the surface): depth cameras return nothing at grazing incidence, and a camera level
  /// with a surface sees it edge-on.
  double min_incidence_deg = 5.0;
  /// "embree" (target-centric), "embree-pixel", "cpu-dda" (the kernels' DDA on the CPU), "cuda"
  /// (the same kernels on an NVIDIA GPU; needs a VANTAGE_WITH_CUDA build), "reference"
  std::string backend = "embree";
  /// cpu-dda and cuda: memory one tile may use, MiB (0: 1 GiB on the CPU, 80% of the free GPU
  /// memory); larger maps are baked in tiles.
  double device_memory_mb = 0;
  int pixel_step = 1;                     ///< pixel-centric: cast every n-th pixel in u and v
  std::string object;                     ///< when set, only its container classes count
  double expected_resolution_m = 0.0;     ///< when > 0, the map must have this resolution

  bool isValid(std::string* error) const;
  int orientations() const { return yaws * static_cast<int>(tilts_deg.size()); }
  double floor() const { return std::isnan(floor_height_m) ? 0.0 : floor_height_m; }
};

/// The floor: the height with the most columns whose lowest seen surface (the top of the lowest
/// occupied run, with free space right above) is there. @return its top-face height (m, map frame).
double detectFloorHeight(const VoxelMap& map);

/// One container: a connected set of surface cells of one class.
struct Container {
  int id = 0;                       ///< 1-based; 0 in the label image means none
  std::string cls, name;
  bool hand_given = false;
  double area_m2 = 0, height_m = 0;  ///< cell count · r², median top height
  std::vector<std::array<double, 2>> outline;  ///< convex hull of its cells, CCW
  int64_t first_target = 0, target_count = 0;  ///< its cells in Targets
};

/// Container cells: the top-face centre of each surface voxel, grouped by container.
struct Targets {
  std::vector<std::array<float, 3>> points;  ///< x, y, z (m)
  std::vector<int32_t> container;            ///< container id per point
  std::vector<int64_t> voxel;                ///< VoxelMap index of the surface voxel
};

/// A horizontal surface found in the map but rejected (for the "no container found" message).
struct SurfaceCandidate {
  double height_m = 0, area_m2 = 0;
  std::string rejected_because;
};

struct ContainerResult {
  std::vector<Container> containers;
  Targets targets;
  std::vector<SurfaceCandidate> rejected;
  double total_area_m2 = 0;
};

/// Paper §3: occupied voxels whose top lies in a class's height band, with clearance_m of free
/// space above (objects up to max_object_height_m tall may stand on them), grouped into
/// 8-connected containers of one height (±1 voxel), filtered by the class's area range.
/// @throws Error listing what was rejected (heights, areas, rule) when nothing is found.
ContainerResult extractContainers(const VoxelMap& map, const Semantics& semantics,
                                  const BakeOptions& options);

/// The potential location map (paper Fig. 3): 2D cells at the map resolution.
struct PotentialMap {
  enum class Cell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2, kContainer = 3 };
  int width = 0, height = 0;
  double resolution_m = 0.05, origin_x_m = 0, origin_y_m = 0;
  std::vector<Cell> cells;         ///< row-major, row 0 at y = origin
  std::vector<int32_t> labels;     ///< container id per cell (0 = none)
  std::vector<uint8_t> navigable;  ///< free after inflating obstacles and unknown by the radius
  size_t at(int ix, int iy) const { return static_cast<size_t>(iy) * width + ix; }
};
PotentialMap buildPotentialMap(const VoxelMap& map, const ContainerResult& containers,
                               const BakeOptions& options);

/// Viewpoint positions on the navigable viewpoint grid and their orientations.
struct Viewpoints {
  int grid_width = 0, grid_height = 0;   ///< viewpoint grid (stride viewpoint_stride_m)
  double stride_m = 0.1, origin_x_m = 0, origin_y_m = 0;
  std::vector<std::array<float, 2>> positions;  ///< x, y (m) of each navigable grid cell
  std::vector<int32_t> cell;                    ///< its grid index (row-major)
  std::vector<double> yaw_rad, tilt_rad;        ///< per orientation o (yaw-major over tilts)
  int orientations() const { return static_cast<int>(yaw_rad.size()); }
  int64_t count() const { return static_cast<int64_t>(positions.size()) * orientations(); }
};
Viewpoints makeViewpoints(const PotentialMap& potential, const BakeOptions& options);

/// The sparse boolean matrix V (rows = viewpoints = position-major, orientation-minor;
/// columns = targets) in CSR form, as scipy.sparse.csr_matrix((data, indices, indptr)) takes it.
struct Visibility {
  std::vector<int64_t> indptr;   ///< rows + 1
  std::vector<int32_t> indices;  ///< sorted column indices of each row
  int64_t rows() const { return static_cast<int64_t>(indptr.size()) - 1; }
  int64_t nnz() const { return indptr.empty() ? 0 : indptr.back(); }
};

struct VisibilityStats {
  int64_t rays = 0;            ///< occlusion or pixel rays cast
  int64_t pairs_tested = 0;    ///< (position, target) pairs within range
  double seconds = 0;          ///< the whole call, wall clock
  double seconds_setup = 0;    ///< building the Embree scene or the OcTree, wall clock
  double ray_seconds = 0;      ///< time inside ray casting calls, summed over threads
                               ///< (cpu-dda, cuda: the count and fill passes, wall clock)
  int tiles = 0;               ///< cpu-dda, cuda: tiles the map was split into
  std::string device;          ///< where the rays ran
};

/// The cpu-dda / cuda bake input: the map as brick-packed occupied/unknown bits, the camera,
/// the camera centres of `positions` (all when empty) and the container cells.
densebake::Problem denseProblem(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& options, const std::vector<int64_t>& positions = {});

/// Computes V with the chosen backend. `only_positions` (optional) restricts the work to those
/// positions (their rows; other rows stay empty) — for sampled comparisons.
/// @param[in] cast_rays false skips occlusion (every frustum-visible pair counts): the floor of
///                      the target-centric stage's cost without rays, for the benchmark.
Visibility computeVisibility(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                             const BakeOptions& options, VisibilityStats* stats = nullptr,
                             const std::vector<int64_t>* only_positions = nullptr,
                             bool cast_rays = true, const ProgressFn& progress = {});

/// The faces between blocking voxels (occupied, and unknown when it occludes; outside the map
/// counts as unknown) and the rest, coplanar neighbours merged greedily into rectangles.
struct QuadMesh;
QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes);

/// S[o][y][x] = |cells seen from (x, y, o)| · r² / TotalA on the viewpoint grid, NaN where no
/// viewpoint is; and the fused map max_o S.
struct Strengths {
  int orientations = 0, width = 0, height = 0;
  std::vector<float> s;      ///< [orientations, height, width]
  std::vector<float> fused;  ///< [height, width]
};
Strengths computeStrengths(const Visibility& v, const Viewpoints& vps, double cell_area_m2,
                           double total_area_m2);

/// Every stage's output, and what each took.
struct BakeResult {
  ContainerResult containers;
  PotentialMap potential;
  Viewpoints viewpoints;
  Visibility visibility;
  CsrPattern visibility_t;  ///< Vᵀ: per container cell, the viewpoints that see it (CHOLMOD)
  Strengths strengths;
  VisibilityStats visibility_stats;
  std::map<std::string, double> seconds;  ///< per phase
  double floor_height_m = 0;              ///< the floor the heights were measured from
};

/// Runs the stages in order: containers → potential map → viewpoints → visibility → strengths.
/// @throws Error from any stage (no container, no navigable viewpoint, bad options, ...).
BakeResult bake(const VoxelMap& map, const Semantics& semantics, const BakeOptions& options,
                const ProgressFn& progress = {});

/// Writes the bundle folder atomically (a temporary folder beside it, then a rename): the
/// manifest (`manifest` plus sizes, timings and every file's SHA-256), potential.pgm/.yaml,
/// labels.png, containers.json, viewpoints.npy, targets.npy, strength.npy, strength_fused.npy,
/// visibility_indptr.npy / visibility_indices.npy (V, CSR), visibility_t_indptr.npy /
/// visibility_t_indices.npy (Vᵀ, CSR) and PNG heatmaps (one per orientation and the fused one).
/// @throws Error when the folder exists and !overwrite, or is not writable.
void writeBundle(const std::filesystem::path& dir, const BakeResult& result,
                 const BakeOptions& options, const nlohmann::json& manifest, bool overwrite);

}  // namespace vantage
