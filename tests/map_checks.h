#pragma once
// Checks on OctoMaps shared by the tests.
#include <octomap/OcTree.h>

#include <cmath>

namespace vantage::test {

enum class State { kUnknown, kFree, kOccupied };

/// The state of the tree's leaf at (x, y, z): unknown where it has none.
inline State stateAt(const octomap::OcTree& t, double x, double y, double z) {
  const octomap::OcTreeNode* n = t.search(x, y, z);
  if (!n) return State::kUnknown;
  return t.isNodeOccupied(n) ? State::kOccupied : State::kFree;
}

/// The top of the support surface nearest `expected_m` over the xy box: among occupied voxels
/// with free space right above them (a surface seen from above), the top closest to expected_m.
inline double surfaceTopNear(const octomap::OcTree& tree, double x0, double y0, double x1,
                             double y1, double expected_m) {
  double best = -1e9;
  const octomap::point3d lo(x0, y0, expected_m - 0.3), hi(x1, y1, expected_m + 0.3);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double top = it.getZ() + it.getSize() / 2;
    const octomap::OcTreeNode* above =
        tree.search(it.getX(), it.getY(), top + tree.getResolution() / 2);
    if (above && !tree.isNodeOccupied(above) &&
        std::abs(top - expected_m) < std::abs(best - expected_m))
      best = top;
  }
  return best;
}

}  // namespace vantage::test
