// Tabletop segmentation (segment.h).
#include "vantage/perception/segment.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

namespace {
using Clock = std::chrono::steady_clock;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Connected components of the points listed in `members` (input indices): over the image's
/// 8-neighbourhood for an organized cloud, with PCL's Euclidean clustering otherwise. Two
/// neighbours join when closer than `tolerance_m`, scaled by depth beyond 1 m in the image case.
std::vector<std::vector<int32_t>> components(const PointCloud& cloud,
                                             const std::vector<int32_t>& members,
                                             double tolerance_m, bool organized) {
  std::vector<std::vector<int32_t>> out;
  const size_t n = cloud.size();
  if (organized) {
    std::vector<uint8_t> in(n, 0), seen(n, 0);
    for (const int32_t i : members) in[static_cast<size_t>(i)] = 1;
    const int W = cloud.width, H = cloud.height;
    std::vector<int32_t> stack;
    for (const int32_t seed : members) {
      if (seen[static_cast<size_t>(seed)]) continue;
      std::vector<int32_t> c;
      stack.assign(1, seed);
      seen[static_cast<size_t>(seed)] = 1;
      while (!stack.empty()) {
        const int32_t i = stack.back();
        stack.pop_back();
        c.push_back(i);
        const auto& p = cloud.points[static_cast<size_t>(i)];
        const double tol = tolerance_m * std::max(1.0, static_cast<double>(p[2]));
        const int u = i % W, v = i / W;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int uu = u + du, vv = v + dv;
            if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
            const int32_t j = vv * W + uu;
            if (!in[static_cast<size_t>(j)] || seen[static_cast<size_t>(j)]) continue;
            const auto& q = cloud.points[static_cast<size_t>(j)];
            const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
            if (dx * dx + dy * dy + dz * dz > tol * tol) continue;
            seen[static_cast<size_t>(j)] = 1;
            stack.push_back(j);
          }
      }
      out.push_back(std::move(c));
    }
    return out;
  }
  Cloud::Ptr pts(new Cloud);
  for (const int32_t i : members) {
    const auto& p = cloud.points[static_cast<size_t>(i)];
    pts->points.emplace_back(p[0], p[1], p[2]);
  }
  pts->width = static_cast<uint32_t>(pts->points.size());
  pts->height = 1;
  if (pts->points.empty()) return out;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pts);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pts);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  for (const auto& f : found) {
    std::vector<int32_t> c;
    for (const int k : f.indices) c.push_back(members[static_cast<size_t>(k)]);
    out.push_back(std::move(c));
  }
  return out;
}
}  // namespace

namespace {

/// The support plane: unit normal n (the camera, the origin, on its positive side) and offset d,
/// n·p + d = 0.
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  double d = 0;
  double height(double x, double y, double z) const {
    return n.x() * x + n.y() * y + n.z() * z + d;
  }
};

Cloud::Ptr pclCloud(std::vector<pcl::PointXYZ> points) {
  Cloud::Ptr c(new Cloud);
  c->points.assign(points.begin(), points.end());
  c->width = static_cast<uint32_t>(c->points.size());
  c->height = 1;
  return c;
}

/// 1a. The finite points RANSAC looks at: every stride-th pixel of every stride-th row of an
/// organized cloud, every stride²-th point of another.
Cloud::Ptr planeSample(const PointCloud& cloud, int stride, bool organized) {
  std::vector<pcl::PointXYZ> kept;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const bool keep = organized ? (static_cast<int>(i % cloud.width) % stride == 0 &&
                                   static_cast<int>(i / cloud.width) % stride == 0)
                                : i % static_cast<size_t>(stride * stride) == 0;
    if (keep && isFinitePoint(cloud.points[i]))
      kept.emplace_back(cloud.points[i][0], cloud.points[i][1], cloud.points[i][2]);
  }
  return pclCloud(std::move(kept));
}

void configurePlaneFitter(const SegmentOptions& o, pcl::SACSegmentation<pcl::PointXYZ>* fitter) {
  pcl::SACSegmentation<pcl::PointXYZ>& sac = *fitter;
  sac.setOptimizeCoefficients(true);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(o.plane_threshold_m);
  sac.setMaxIterations(o.plane_iterations);
  if (o.up) {
    sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    sac.setAxis(Eigen::Vector3f(static_cast<float>((*o.up)[0]), static_cast<float>((*o.up)[1]),
                                static_cast<float>((*o.up)[2]))
                    .normalized());
    sac.setEpsAngle(o.up_tolerance_deg * M_PI / 180.0);
  } else {
    sac.setModelType(pcl::SACMODEL_PLANE);
  }
}

/// The sample without the points at `indices`.
Cloud::Ptr without(const Cloud& sample, const std::vector<int>& indices) {
  std::vector<uint8_t> drop(sample.points.size(), 0);
  for (const int k : indices) drop[static_cast<size_t>(k)] = 1;
  std::vector<pcl::PointXYZ> rest;
  for (size_t k = 0; k < sample.points.size(); ++k)
    if (!drop[k]) rest.push_back(sample.points[k]);
  return pclCloud(std::move(rest));
}

/// 1b. RANSAC: up to four planes, each one at the wrong distance set aside before the next try.
std::optional<Plane> fitSupportPlane(Cloud::Ptr sample, const SegmentOptions& o) {
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  configurePlaneFitter(o, &sac);
  for (int attempt = 0; attempt < 4 && sample->points.size() >= 3; ++attempt) {
    sac.setInputCloud(sample);
    pcl::PointIndices sample_inliers;
    pcl::ModelCoefficients coef;
    try {
      sac.segment(sample_inliers, coef);
    } catch (const std::exception&) {
      coef.values.clear();
    }
    if (coef.values.size() != 4 || sample_inliers.indices.size() < 3) break;
    Plane p;
    p.n = Eigen::Vector3d(coef.values[0], coef.values[1], coef.values[2]);
    p.d = coef.values[3] / p.n.norm();
    p.n.normalize();
    if (p.d < 0) {  // the camera (the origin) on the positive side
      p.n = -p.n;
      p.d = -p.d;
    }
    if (p.d >= o.min_plane_distance_m && p.d <= o.max_plane_distance_m) return p;
    sample = without(*sample, sample_inliers.indices);  // set this plane aside and look again
  }
  return std::nullopt;
}

/// 2a. Every finite point (as PCL points, with their input indices) and the plane's inliers
/// among them, labelled −1.
struct PlanePoints {
  Cloud::Ptr all;
  std::vector<int32_t> index_of, inliers;  ///< all's point → input index; the plane's inliers
};
PlanePoints planePoints(const PointCloud& cloud, const Plane& pl, double threshold_m,
                        std::vector<int32_t>* label) {
  PlanePoints out;
  std::vector<pcl::PointXYZ> all;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!isFinitePoint(p)) continue;
    if (std::abs(pl.height(p[0], p[1], p[2])) <= threshold_m) {
      (*label)[i] = -1;
      out.inliers.push_back(static_cast<int32_t>(i));
    }
    all.emplace_back(p[0], p[1], p[2]);
    out.index_of.push_back(static_cast<int32_t>(i));
  }
  out.all = pclCloud(std::move(all));
  return out;
}

/// 2b. The inliers the hull is made of: their largest connected piece (the plane's inliers also
/// include stripes of walls and chairs at the table's height, which would widen the hull and let
/// the walls into the prism), or all of them.
std::vector<int32_t> hullMembers(const PointCloud& cloud, const std::vector<int32_t>& inliers,
                                 const SegmentOptions& o, bool organized) {
  if (!o.hull_of_largest_piece) return inliers;
  const int stride = o.plane_stride_px;
  // Unorganized: cluster a subsample (PCL's k-d tree over every inlier would dominate).
  std::vector<int32_t> pool;
  if (organized)
    pool = inliers;
  else
    for (size_t k = 0; k < inliers.size(); k += static_cast<size_t>(stride * stride))
      pool.push_back(inliers[k]);
  auto pieces = components(cloud, pool, organized ? 0.02 : 0.02 * stride, organized);
  size_t best = 0;
  for (size_t k = 1; k < pieces.size(); ++k)
    if (pieces[k].size() > pieces[best].size()) best = k;
  return pieces.empty() ? std::vector<int32_t>{} : std::move(pieces[best]);
}

/// 2c. The 2D convex hull of the members projected on the plane (empty when it has none).
Cloud::Ptr planarHull(const PointCloud& cloud, const std::vector<int32_t>& members, const Plane& pl,
                      int stride) {
  std::vector<pcl::PointXYZ> projected;
  for (size_t k = 0; k < members.size(); k += static_cast<size_t>(stride * stride)) {
    const auto& p = cloud.points[static_cast<size_t>(members[k])];
    const double h = pl.height(p[0], p[1], p[2]);
    projected.emplace_back(p[0] - h * pl.n.x(), p[1] - h * pl.n.y(), p[2] - h * pl.n.z());
  }
  const Cloud::Ptr hull_input = pclCloud(std::move(projected));
  Cloud::Ptr hull(new Cloud);
  if (hull_input->points.size() >= 3) {
    pcl::ConvexHull<pcl::PointXYZ> ch;
    ch.setDimension(2);
    ch.setInputCloud(hull_input);
    try {
      ch.reconstruct(*hull);
    } catch (const std::exception&) {
      hull->clear();
    }
  }
  return hull;
}

/// 2d. The input indices of the points in the prism above the hull, on the camera's side.
std::vector<int32_t> prismCandidates(const PlanePoints& pp, const Cloud::Ptr& hull, const Plane& pl,
                                     const SegmentOptions& o) {
  const double lo = o.min_height_m > 0 ? o.min_height_m : o.plane_threshold_m + 0.005;
  pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
  prism.setInputCloud(pp.all);
  prism.setInputPlanarHull(hull);
  // PCL measures heights along the plane normal it fits to the hull, whose sign need not be the
  // camera's side: take the band on both sides and keep the camera's side below.
  prism.setHeightLimits(-o.max_height_m, o.max_height_m);
  pcl::PointIndices in_prism;
  prism.segment(in_prism);
  std::vector<int32_t> candidates;
  for (const int k : in_prism.indices) {
    const auto& p = pp.all->points[static_cast<size_t>(k)];
    const double h = pl.height(p.x, p.y, p.z);
    if (h > lo && h < o.max_height_m) candidates.push_back(pp.index_of[static_cast<size_t>(k)]);
  }
  return candidates;
}

/// A cluster's footprint on the plane (a 2D basis of it, subsampled to at most 400 points), its
/// extent and its top's height.
struct Foot {
  std::vector<std::array<double, 2>> xy;
  double top = 0, x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
};
Foot footprint(const PointCloud& cloud, const std::vector<int32_t>& cluster, const Plane& pl,
               const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Foot f;
  const size_t step = std::max<size_t>(1, cluster.size() / 400);
  for (size_t m = 0; m < cluster.size(); ++m) {
    const auto& q = cloud.points[static_cast<size_t>(cluster[m])];
    const Eigen::Vector3d p(q[0], q[1], q[2]);
    const double x = p.dot(e1), y = p.dot(e2);
    f.top = std::max(f.top, p.dot(pl.n) + pl.d);
    f.x0 = std::min(f.x0, x);
    f.x1 = std::max(f.x1, x);
    f.y0 = std::min(f.y0, y);
    f.y1 = std::max(f.y1, y);
    if (m % step == 0) f.xy.push_back({x, y});
  }
  return f;
}

double footGap(const Foot& a, const Foot& b) {
  double best = 1e300;
  for (const auto& p : a.xy)
    for (const auto& q : b.xy) best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1]));
  return best;
}

/// 3a. Pieces of one occluded object joined: two pieces join when their footprints come within
/// merge_gap_m of each other, their tops agree within merge_height_m and together they are no
/// wider than an object.
void mergeOccludedPieces(const PointCloud& cloud, const Plane& pl, const SegmentOptions& o,
                         std::vector<std::vector<int32_t>>* clusters) {
  const Eigen::Vector3d e1 = pl.n.unitOrthogonal(), e2 = pl.n.cross(e1);
  std::vector<Foot> feet;
  for (const auto& c : *clusters) feet.push_back(footprint(cloud, c, pl, e1, e2));
  std::vector<int> parent(clusters->size());
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = static_cast<int>(k);
  auto root = [&](int k) {
    while (parent[static_cast<size_t>(k)] != k) k = parent[static_cast<size_t>(k)];
    return k;
  };
  for (size_t a = 0; a < clusters->size(); ++a)
    for (size_t b = a + 1; b < clusters->size(); ++b) {
      const Foot &fa = feet[a], &fb = feet[b];
      const double wide = std::max(std::max(fa.x1, fb.x1) - std::min(fa.x0, fb.x0),
                                   std::max(fa.y1, fb.y1) - std::min(fa.y0, fb.y0));
      if (std::abs(fa.top - fb.top) < o.merge_height_m && wide <= o.merge_max_width_m &&
          footGap(fa, fb) < o.merge_gap_m)
        parent[static_cast<size_t>(root(static_cast<int>(b)))] = root(static_cast<int>(a));
    }
  std::vector<std::vector<int32_t>> merged(clusters->size());
  for (size_t k = 0; k < clusters->size(); ++k) {
    auto& into = merged[static_cast<size_t>(root(static_cast<int>(k)))];
    into.insert(into.end(), (*clusters)[k].begin(), (*clusters)[k].end());
  }
  clusters->clear();
  for (auto& m : merged)
    if (!m.empty()) clusters->push_back(std::move(m));
}

/// 3b. The clusters of an accepted size, largest first, their points labelled 1, 2, ...
void keepClusters(std::vector<std::vector<int32_t>> clusters, const SegmentOptions& o,
                  TabletopSegmentation* s) {
  for (auto& c : clusters)
    if (static_cast<int>(c.size()) >= o.min_cluster_points &&
        static_cast<int>(c.size()) <= o.max_cluster_points) {
      std::sort(c.begin(), c.end());
      s->clusters.push_back(std::move(c));
    }
  std::sort(s->clusters.begin(), s->clusters.end(),
            [](const auto& a, const auto& b) { return a.size() > b.size(); });
  for (size_t k = 0; k < s->clusters.size(); ++k)
    for (const int32_t i : s->clusters[k])
      s->label[static_cast<size_t>(i)] = static_cast<int32_t>(k + 1);
}

/// One support and its objects. `removed` gets the points the next support's search must not
/// see again: the support piece's inliers and everything in its prism.
TabletopSegmentation segmentOne(const PointCloud& cloud, const SegmentOptions& o,
                                std::vector<int32_t>* removed) {
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  TabletopSegmentation s;
  const size_t n = cloud.size();
  s.label.assign(n, 0);
  const bool organized =
      o.organized && cloud.organized() && static_cast<size_t>(cloud.width) * cloud.height == n;

  // 1. The plane, by RANSAC on a subsample.
  auto t = Clock::now();
  const Cloud::Ptr sample = planeSample(cloud, o.plane_stride_px, organized);
  if (sample->points.size() < 3) {
    s.problem = "the cloud has fewer than 3 finite points";
    return s;
  }
  const std::optional<Plane> plane = fitSupportPlane(sample, o);
  s.seconds["plane"] = since(t);
  if (!plane) {
    s.problem = o.up ? "no plane within the tolerance of horizontal at the expected distance"
                     : "no plane in the cloud at the expected distance";
    return s;
  }
  s.plane_found = true;
  s.plane = {plane->n.x(), plane->n.y(), plane->n.z(), plane->d};

  // 2. Inliers over the whole cloud, the hull of their largest piece, the prism above it.
  t = Clock::now();
  const PlanePoints pp = planePoints(cloud, *plane, o.plane_threshold_m, &s.label);
  s.plane_inliers = static_cast<int64_t>(pp.inliers.size());
  std::vector<int32_t> members = hullMembers(cloud, pp.inliers, o, organized);
  const Cloud::Ptr hull = planarHull(cloud, members, *plane, o.plane_stride_px);
  s.seconds["hull"] = since(t);
  if (hull->points.size() < 3) {
    s.problem = "the plane's points have no 2D outline";
    return s;
  }
  t = Clock::now();
  const std::vector<int32_t> candidates = prismCandidates(pp, hull, *plane, o);
  s.above_plane = static_cast<int64_t>(candidates.size());
  s.seconds["prism"] = since(t);
  if (removed) {
    *removed = std::move(members);
    removed->insert(removed->end(), candidates.begin(), candidates.end());
  }

  // 3. Clusters.
  t = Clock::now();
  std::vector<std::vector<int32_t>> clusters =
      components(cloud, candidates, o.cluster_tolerance_m, organized);
  if (o.merge_gap_m > 0 && clusters.size() > 1) mergeOccludedPieces(cloud, *plane, o, &clusters);
  keepClusters(std::move(clusters), o, &s);
  s.seconds["clusters"] = since(t);
  return s;
}

}  // namespace

TabletopSegmentation segmentTabletop(const PointCloud& cloud, const SegmentOptions& o) {
  std::string why;
  if (!o.isValid(&why)) throw Error(why);
  const bool organized = o.organized && cloud.organized() &&
                         static_cast<size_t>(cloud.width) * cloud.height == cloud.size();
  std::vector<int32_t> removed;
  TabletopSegmentation s = segmentOne(cloud, o, o.max_supports > 1 ? &removed : nullptr);
  s.cluster_support.assign(s.clusters.size(), 0);
  if (!s.plane_found || o.max_supports <= 1 || !organized) return s;
  // Further supports: the points of the ones found so far hidden (NaN keeps the image grid).
  PointCloud rest = cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int k = 1; k < o.max_supports; ++k) {
    for (const int32_t i : removed) rest.points[static_cast<size_t>(i)] = {nan, nan, nan};
    removed.clear();
    const TabletopSegmentation next = segmentOne(rest, o, &removed);
    for (const auto& [stage, sec] : next.seconds) s.seconds[stage] += sec;
    if (!next.plane_found || removed.empty()) break;
    s.more_planes.push_back(next.plane);
    s.above_plane += next.above_plane;
    for (size_t i = 0; i < next.label.size(); ++i)
      if (next.label[i] == -1 && s.label[i] == 0) s.label[i] = -1;
    for (const auto& c : next.clusters) {
      s.clusters.push_back(c);
      s.cluster_support.push_back(k);
      for (const int32_t i : c)
        s.label[static_cast<size_t>(i)] = static_cast<int32_t>(s.clusters.size());
    }
  }
  return s;
}

}  // namespace vantage
