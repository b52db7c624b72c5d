#pragma once
/// @file grid2d.h
/// Operations on 2D cell masks (row-major, width × height, row 0 at the map's lowest y): what the
/// mapping robot and the searching robot share about where a round robot fits.

#include <cstdint>
#include <vector>

namespace vantage {

/// The cells where a round robot of radius_m fits: free cells with no non-free cell of the grid
/// within radius_m, centre to centre (the free mask eroded by the robot's disk).
/// @param[in] free   1 = free, per cell (width × height)
/// @param[in] cell_m the cells' edge length
/// @return 1 = the robot's centre may stand here.
std::vector<uint8_t> erodeByDisk(const std::vector<uint8_t>& free, int32_t width, int32_t height,
                                 double cell_m, double radius_m);

}  // namespace vantage
