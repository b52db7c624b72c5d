#include "vantage/core/point_cloud.h"

namespace vantage {

size_t PointCloud::finiteCount() const {
  size_t n = 0;
  for (const auto& p : points) n += isFinitePoint(p);
  return n;
}

}  // namespace vantage
