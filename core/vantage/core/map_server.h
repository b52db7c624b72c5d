#pragma once
/// @file occupancy_grid.h
/// A 2D occupancy grid as ROS map_server keeps it: a PGM image plus a YAML with resolution,
/// origin and thresholds. Row 0 of `cells` is the *bottom* row of the map (y = origin.y), i.e.
/// the PGM's last row: indices follow the map frame, not the image.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace vantage {

struct OccupancyGrid2D {
  enum class Cell : uint8_t { kFree = 0, kOccupied = 100, kUnknown = 255 };
  int width = 0, height = 0;
  double resolution_m = 0.05;
  double origin_x_m = 0, origin_y_m = 0, origin_yaw_rad = 0;
  std::vector<Cell> cells;  ///< width * height, row-major from the bottom row

  Cell at(int ix, int iy) const { return cells[static_cast<size_t>(iy) * width + ix]; }
  double cellCentreX(int ix) const { return origin_x_m + (ix + 0.5) * resolution_m; }
  double cellCentreY(int iy) const { return origin_y_m + (iy + 0.5) * resolution_m; }
};

/// Reads a map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh;
/// mode trinary) and its PGM, classifying pixels as map_server does. Both must be regular files
/// (a FIFO or device is refused before it is opened); the PGM's declared size is checked against
/// its length before its pixels are allocated.
/// @param[in] required_image when not empty, the YAML's `image:` must be exactly this plain file
///            name, read beside the YAML (a bake bundle's potential map: nothing outside the
///            bundle, nothing its manifest does not hash); otherwise any path, relative to the
///            YAML's folder, as map_server takes it.
/// @throws Error naming the file and the problem.
OccupancyGrid2D readMapServerYaml(const std::filesystem::path& yaml_path,
                                  const std::string& required_image = {});

/// Writes a map_server pair: `yaml_path` and, beside it, the PGM `image_name` (P5). `pixels` are
/// grey values, row 0 = the bottom row of the map (y = origin), as in OccupancyGrid2D; map_server
/// reads 0 as occupied, 254 as free and 205 as unknown (negate 0, thresholds 0.65 / 0.196).
/// @throws Error on I/O failure.
void writeMapServerPair(const std::filesystem::path& yaml_path, const std::string& image_name,
                        int width, int height, const std::vector<uint8_t>& pixels,
                        double resolution_m, double origin_x_m, double origin_y_m);

}  // namespace vantage
