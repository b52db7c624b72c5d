#pragma once
/// @file coverage.h
/// The coverage ceiling of a bake: the share of the container area that some reachable viewpoint
/// sees, and for every other container cell why not, with the option that would change it. A
/// search can never explore more than this; a sim's coverage is measured against it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/core/sparse.h"
#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/containers.h"
#include "vantage/precompute/viewpoints.h"

namespace vantage {

/// Why no reachable viewpoint sees a container cell, checked in this order.
enum class Unseen : uint8_t {
  kCutOff,          ///< viewpoints do see it, but none is in the region reachable from the start
  kAboveCamera,     ///< level with or above the camera: seen edge-on (below the incidence limit)
                    ///< from everywhere within range, or facing away from it
  kOutOfRange,      ///< no navigable position within the camera's depth range of it
  kOutsideFrustum,  ///< within range and above the incidence limit, never inside the image
                    ///< (the pitch and tilts point the camera elsewhere)
  kOccluded,        ///< in some reachable view's frustum, but the map blocks every ray to it
};
inline constexpr int kUnseenCauses = 5;
/// "cut_off", "above_camera", "out_of_range", "outside_frustum", "occluded".
const char* unseenName(Unseen u);

struct ContainerCoverage {
  int id = 0;
  std::string name, cls;
  int64_t cells = 0, visible = 0;
  std::array<int64_t, kUnseenCauses> unseen{};
};

struct CoverageReport {
  double cell_area_m2 = 0;
  int64_t cells = 0, visible = 0;
  std::array<int64_t, kUnseenCauses> unseen{};
  std::vector<ContainerCoverage> containers;
  /// How the reachable region was chosen: "start poses A, B" or "the largest navigable region".
  std::string region;
  int64_t positions = 0, positions_reachable = 0;
  double highest_unseen_top_m = 0;  ///< above the floor, among kAboveCamera cells
  /// The share of the container area some reachable viewpoint sees (1 with no cell).
  double ceiling() const { return cells ? static_cast<double>(visible) / cells : 1.0; }
  /// For each cause with cells, largest first: "12.3 m² (40%) above or level with the camera
  /// (1.0 m): raise camera_height_m above 1.2 m" — option fields by their struct names.
  std::vector<std::string> advice(const BakeOptions& options) const;
  /// The option fields advice() names, for the front ends to spell.
  static std::vector<std::string> adviceOptions();
  /// The report as a JSON object (manifest.json's "coverage").
  std::string json() const;
};

/// The coverage ceiling of a bake. `starts` (x, y in metres) choose the reachable region: the
/// navigable positions 4-connected (the travel grid's moves) to the position nearest each start;
/// without starts, the largest connected region. `visibility_t`: Vᵀ's rows (BakeResult's packed
/// Vᵀ, or a bundle's).
CoverageReport coverageCeiling(const ContainerResult& containers, const Viewpoints& vps,
                               const PackedRows& visibility_t, const BakeOptions& options,
                               const std::vector<std::array<double, 2>>& starts);

}  // namespace vantage
