// The explored mask from a point cloud (observe.h, paper §4.3).
#include "vantage/perception/observe.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

ContainerCells ContainerCells::of(const Bundle& b) {
  // The potential map's grid as read from its PGM (which Bundle::load checked against the
  // manifest), so the column table is never larger than a file the bundle really holds.
  ContainerCells c;
  const auto& g = b.potential;
  c.width = g.width;
  c.height = g.height;
  c.origin_x_m = g.origin_x_m;
  c.origin_y_m = g.origin_y_m;
  c.resolution_m = g.resolution_m;
  const float* t = b.targets.as<float>();
  c.tops.resize(static_cast<size_t>(b.cells()));
  for (int64_t i = 0; i < b.cells(); ++i) c.tops[i] = {t[4 * i], t[4 * i + 1], t[4 * i + 2]};
  return c;
}

CloudObserver::CloudObserver(const Bundle& b, const ObserveOptions& options)
    : CloudObserver(ContainerCells::of(b), b.manifest.camera.camera, options) {}

CloudObserver::CloudObserver(ContainerCells cells, const kernels::PinholeCamera& camera,
                             const ObserveOptions& options)
    : cells_(std::move(cells)), camera_(camera), options_(options) {
  if (!(options.height_tolerance_m >= 0 && options.height_tolerance_m < 1.0))
    throw Error("height_tolerance_m must be in [0, 1) m (0: one voxel)", {"height_tolerance_m"});
  if (options.min_points_per_cell < 1 || options.min_points_per_cell > 100000)
    throw Error("min_points_per_cell must be 1 to 100000", {"min_points_per_cell"});
  if (!(cells_.resolution_m > 0) || cells_.width < 0 || cells_.height < 0 ||
      static_cast<int64_t>(cells_.width) * cells_.height > (int64_t{1} << 28))
    throw Error("container cells need a grid with resolution > 0 and at most 2^28 columns");
  tolerance_m_ = options.height_tolerance_m > 0 ? options.height_tolerance_m : cells_.resolution_m;
  const size_t columns = static_cast<size_t>(cells_.width) * cells_.height;
  std::vector<int64_t> column_of(cells_.tops.size());
  column_start_.assign(columns + 1, 0);
  for (size_t c = 0; c < cells_.tops.size(); ++c) {
    const auto& t = cells_.tops[c];
    const double fi = std::floor((t[0] - cells_.origin_x_m) / cells_.resolution_m);
    const double fj = std::floor((t[1] - cells_.origin_y_m) / cells_.resolution_m);
    if (!(fi >= 0 && fj >= 0 && fi < cells_.width && fj < cells_.height))
      throw Error("container cell " + std::to_string(c) +
                  " lies outside its grid (a bundle: re-run vantage bake)");
    column_of[c] = static_cast<int64_t>(fj) * cells_.width + static_cast<int64_t>(fi);
    ++column_start_[static_cast<size_t>(column_of[c]) + 1];
  }
  for (size_t k = 0; k < columns; ++k) column_start_[k + 1] += column_start_[k];
  cells_in_column_.resize(cells_.tops.size());
  std::vector<int32_t> fill(column_start_.begin(), column_start_.end() - 1);
  for (size_t c = 0; c < cells_.tops.size(); ++c)
    cells_in_column_[static_cast<size_t>(fill[static_cast<size_t>(column_of[c])]++)] =
        static_cast<int32_t>(c);
}

int32_t CloudObserver::lookup(double x, double y, double z) const {
  const double fi = std::floor((x - cells_.origin_x_m) / cells_.resolution_m);
  const double fj = std::floor((y - cells_.origin_y_m) / cells_.resolution_m);
  if (!(fi >= 0 && fj >= 0 && fi < cells_.width && fj < cells_.height)) return kNoColumn;
  const size_t col = static_cast<size_t>(fj) * cells_.width + static_cast<size_t>(fi);
  int32_t best = -1;
  double best_dz = tolerance_m_;
  for (int32_t k = column_start_[col]; k < column_start_[col + 1]; ++k) {
    const int32_t c = cells_in_column_[static_cast<size_t>(k)];
    const double dz = std::abs(z - cells_.tops[static_cast<size_t>(c)][2]);
    if (dz <= best_dz) {
      best_dz = dz;
      best = c;
    }
  }
  return best;
}

int32_t CloudObserver::cellAt(double x, double y, double z) const {
  const int32_t c = lookup(x, y, z);
  return c == kNoColumn ? -1 : c;
}

Observation CloudObserver::observe(const PointCloud& cloud, const Eigen::Isometry3d& T_map_cloud,
                                   const std::vector<uint8_t>& explored) const {
  Observation o;
  o.points = static_cast<int64_t>(cloud.size());
  const int64_t m = cells();
  if (!explored.empty() && static_cast<int64_t>(explored.size()) != m)
    throw Error("the explored mask has " + std::to_string(explored.size()) +
                " cells, the container cells " + std::to_string(m) +
                "; use a mask written for this bundle");
  const Eigen::Isometry3d T_map_sensor = T_map_cloud * cloud.sensor_pose;
  // Depth of a map point along the sensor's optical axis: forward · (p − c).
  const Eigen::Vector3d forward = T_map_sensor.linear().col(2);
  const double forward_c = forward.dot(T_map_sensor.translation());
  const Eigen::Matrix3f R = T_map_cloud.linear().cast<float>();
  const Eigen::Vector3f t = T_map_cloud.translation().cast<float>();
  const auto& cam = camera_;
  const double min_depth = options_.clip_to_depth_range ? cam.min_range_m : -1e300;
  const double max_depth = options_.clip_to_depth_range ? cam.max_range_m : 1e300;
  std::vector<int32_t> hits(static_cast<size_t>(m), 0);
  std::vector<double> far_depths;  // a sample, to tell the user the depths when all are out
  for (const auto& p : cloud.points) {
    if (!isFinitePoint(p)) {
      ++o.non_finite;
      continue;
    }
    const Eigen::Vector3f q = R * Eigen::Vector3f(p[0], p[1], p[2]) + t;
    const double depth = forward.dot(q.cast<double>()) - forward_c;
    if (!(depth >= min_depth && depth <= max_depth)) {
      ++o.out_of_range;
      if (far_depths.size() < 4096) far_depths.push_back(depth);
      continue;
    }
    const int32_t c = lookup(q.x(), q.y(), q.z());
    if (c == kNoColumn) {
      ++o.off_map;
      continue;
    }
    if (c < 0) {
      ++o.off_container;
      continue;
    }
    ++o.used;
    if (++hits[static_cast<size_t>(c)] == options_.min_points_per_cell) o.seen_cells.push_back(c);
  }
  std::sort(o.seen_cells.begin(), o.seen_cells.end());
  for (const int32_t c : o.seen_cells)
    if (explored.empty() || !explored[static_cast<size_t>(c)]) o.new_cells.push_back(c);
  o.new_area_m2 = static_cast<double>(o.new_cells.size()) * cellArea();

  const int64_t finite = o.points - o.non_finite;
  std::ostringstream why;
  if (o.points == 0) {
    why << "the cloud is empty";
  } else if (finite == 0) {
    why << "every point of the cloud is NaN (no return anywhere)";
  } else if (o.out_of_range == finite) {
    std::nth_element(far_depths.begin(), far_depths.begin() + far_depths.size() / 2,
                     far_depths.end());
    const double median = far_depths[far_depths.size() / 2];
    why << "every point is outside the camera's depth range " << cam.min_range_m << "-"
        << cam.max_range_m << " m (median depth " << median << " m)";
    if (median > 20 * cam.max_range_m) why << "; is the cloud in millimetres? PCD is in metres";
    if (median < 0) why << "; the points are behind the camera: wrong frame or pose";
  } else if (o.off_map == finite - o.out_of_range) {
    why << "no point falls on the map: a cloud in the camera frame needs the camera's pose, a "
           "cloud already in the map frame needs none";
  }
  o.problem = why.str();
  if (o.problem.empty() && o.used == 0) {
    std::ostringstream w;
    w << "no point lies within " << tolerance_m_ << " m of a container top: the view shows no "
      << "container (or the pose is wrong)";
    o.warnings.push_back(w.str());
  }
  return o;
}

int64_t applyObservation(const Observation& o, SearchState* state) {
  int64_t n = 0;
  for (const int32_t c : o.new_cells) n += state->explore(c);
  return n;
}

}  // namespace vantage
