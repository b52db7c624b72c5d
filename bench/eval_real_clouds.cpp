// observe() on real Kinect frames (issue: the depth camera, "Real clouds"). Usage:
//   eval_real_clouds [--resolution 0.05] [--out out/real_clouds] DATA_DIR
// DATA_DIR is ../shared/data/pcd_tabletop. The frames come in the camera frame with no pose, so
// the camera's pose is found from the table: RANSAC (PCL, 1 cm) fits the dominant plane, whose
// normal (turned towards the camera) becomes the map's up axis and whose offset the camera's
// height above the table; the map's x axis is the camera's forward direction projected onto the
// plane. The table is then a container whose cells cover the frame's footprint at the plane's
// height, and observe() estimates its visible area by the paper's voxel method. For the mOSD
// frames (per-point labels: 1–9 table) that estimate is compared with the labelled table points
// voxelised the same way and with their convex hull's area.
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/pcd.h"

using namespace vantage;
namespace fs = std::filesystem;

namespace {

constexpr double kTableZ = 0.75;  // the table top's height in the made-up map frame

/// Area of the convex hull of 2D points.
double hullArea(std::vector<std::array<double, 2>> p) {
  return polygonArea(convexHull(std::move(p)));
}

struct Frame {
  std::string name, kind;
  int64_t finite = 0, table_points = 0, inliers = 0;
  double height_m = 0, tilt_deg = 0;
  double voxel_m2 = 0, labelled_voxel_m2 = NAN, labelled_hull_m2 = NAN, inlier_hull_m2 = 0;
};

/// Reads the per-point labels of `file` into *labelled where the frame has a "label" field (mOSD;
/// PCL maps fields by name). @return whether it has one.
bool readLabels(const fs::path& file, pcl::PointCloud<pcl::PointXYZL>* labelled) {
  bool has_labels = false;
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(file.string(), blob) == 0)
    for (const auto& fld : blob.fields) has_labels |= fld.name == "label";
  if (has_labels) pcl::fromPCLPointCloud2(blob, *labelled);
  return has_labels;
}

/// The finite points of `cloud`, in its frame, as an unorganized PCL cloud.
pcl::PointCloud<pcl::PointXYZ>::Ptr finitePoints(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<size_t> index_of;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (isFinitePoint(cloud.points[i])) {
      pts->points.emplace_back(cloud.points[i][0], cloud.points[i][1], cloud.points[i][2]);
      index_of.push_back(i);
    }
  pts->width = static_cast<uint32_t>(pts->points.size());
  pts->height = 1;
  return pts;
}

/// The table plane n·p + d = 0 in the camera frame, n a unit vector towards the camera, d ≥ 0
/// its distance (the camera at the origin is above the table).
struct Plane {
  Eigen::Vector3d n;
  double d = 0;
};

/// RANSAC (PCL, 1 cm, 1000 iterations) for the dominant plane of `pts`; its inliers go to
/// *inliers. Throws Error naming `file` when none is found.
Plane fitTablePlane(const pcl::PointCloud<pcl::PointXYZ>::Ptr& pts, const fs::path& file,
                    pcl::PointIndices* inliers) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.01);
  seg.setMaxIterations(1000);
  seg.setInputCloud(pts);
  pcl::ModelCoefficients coef;
  seg.segment(*inliers, coef);
  if (coef.values.size() != 4 || inliers->indices.empty())
    throw Error(file.string() + ": no plane found");
  Plane plane;
  plane.n = Eigen::Vector3d(coef.values[0], coef.values[1], coef.values[2]);
  plane.d = coef.values[3] / plane.n.norm();
  plane.n.normalize();
  if (plane.d < 0) {
    plane.n = -plane.n;
    plane.d = -plane.d;
  }
  return plane;
}

/// T_map_camera from the table plane: up is the plane's normal, x the camera's forward
/// direction projected onto the plane, the table top at kTableZ. @param[out] tilt_deg the
/// camera's pitch against the plane.
Eigen::Isometry3d cameraPoseFromPlane(const Plane& plane, double* tilt_deg) {
  const Eigen::Vector3d& n = plane.n;
  const Eigen::Vector3d forward(0, 0, 1);
  const Eigen::Vector3d x = (forward - forward.dot(n) * n).normalized();
  const Eigen::Vector3d y = n.cross(x);
  *tilt_deg = std::acos(std::clamp(-forward.dot(n), -1.0, 1.0)) * 180 / M_PI;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // T_map_camera
  T.linear().row(0) = x.transpose();
  T.linear().row(1) = y.transpose();
  T.linear().row(2) = n.transpose();
  T.translation() = Eigen::Vector3d(0, 0, kTableZ + plane.d);
  return T;
}

/// The container: every column under the footprint of `pts` (camera frame, T_M_C = T), top at
/// the plane, cells of `resolution` m.
ContainerCells footprintCells(const pcl::PointCloud<pcl::PointXYZ>& pts, const Eigen::Isometry3d& T,
                              double resolution) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : pts.points) {
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    x0 = std::min(x0, q.x());
    y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x());
    y1 = std::max(y1, q.y());
  }
  ContainerCells cells;
  cells.resolution_m = resolution;
  cells.origin_x_m = std::floor(x0 / resolution) * resolution;
  cells.origin_y_m = std::floor(y0 / resolution) * resolution;
  cells.width = static_cast<int32_t>(std::ceil((x1 - cells.origin_x_m) / resolution)) + 1;
  cells.height = static_cast<int32_t>(std::ceil((y1 - cells.origin_y_m) / resolution)) + 1;
  for (int j = 0; j < cells.height; ++j)
    for (int i = 0; i < cells.width; ++i)
      cells.tops.push_back({static_cast<float>(cells.origin_x_m + (i + 0.5) * resolution),
                            static_cast<float>(cells.origin_y_m + (j + 0.5) * resolution),
                            static_cast<float>(kTableZ)});
  return cells;
}

/// Area (m²) of the convex hull of the plane inliers' map-frame x, y.
double inlierHullArea(const pcl::PointCloud<pcl::PointXYZ>& pts, const pcl::PointIndices& inliers,
                      const Eigen::Isometry3d& T) {
  std::vector<std::array<double, 2>> inlier_xy;
  for (const int i : inliers.indices) {
    const auto& p = pts.points[static_cast<size_t>(i)];
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    inlier_xy.push_back({q.x(), q.y()});
  }
  return hullArea(inlier_xy);
}

/// The labelled table points (labels 1–9), voxelised by `obs` and as a convex hull, into
/// f->table_points, f->labelled_voxel_m2 and f->labelled_hull_m2.
void labelledTableAreas(const pcl::PointCloud<pcl::PointXYZL>& labelled, const Eigen::Isometry3d& T,
                        const CloudObserver& obs, double resolution, Frame* f) {
  std::set<int32_t> columns;
  std::vector<std::array<double, 2>> xy;
  for (size_t i = 0; i < labelled.size(); ++i) {
    const auto& p = labelled.points[i];
    if (p.label < 1 || p.label > 9 || !std::isfinite(p.z)) continue;
    ++f->table_points;
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    if (const int32_t c = obs.cellAt(q.x(), q.y(), q.z()); c >= 0) columns.insert(c);
    xy.push_back({q.x(), q.y()});
  }
  f->labelled_voxel_m2 = static_cast<double>(columns.size()) * resolution * resolution;
  f->labelled_hull_m2 = hullArea(xy);
}

Frame evaluate(const fs::path& file, const std::string& kind, double resolution) {
  Frame f;
  f.name = file.stem().string();
  f.kind = kind;
  PointCloud cloud = readPcd(file);  // the project's reader (x, y, z, VIEWPOINT)
  // These frames are in the camera frame; some carry VIEWPOINT 0 1 0 0 (SOURCES.md): ignore it.
  cloud.sensor_pose = Eigen::Isometry3d::Identity();
  pcl::PointCloud<pcl::PointXYZL> labelled;
  const bool has_labels = readLabels(file, &labelled);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr pts = finitePoints(cloud);
  f.finite = static_cast<int64_t>(pts->size());
  pcl::PointIndices inliers;
  const Plane plane = fitTablePlane(pts, file, &inliers);
  f.inliers = static_cast<int64_t>(inliers.indices.size());
  f.height_m = plane.d;  // the camera's distance from the table plane
  const Eigen::Isometry3d T = cameraPoseFromPlane(plane, &f.tilt_deg);
  const ContainerCells cells = footprintCells(*pts, T, resolution);
  kernels::PinholeCamera kinect;  // Kinect v1 range 0.5–4 m
  const CloudObserver obs(cells, kinect);
  const Observation o = obs.observe(cloud, T, {});
  if (!o.problem.empty()) throw Error(file.string() + ": " + o.problem);
  f.voxel_m2 = static_cast<double>(o.seen_cells.size()) * resolution * resolution;
  f.inlier_hull_m2 = inlierHullArea(*pts, inliers, T);
  if (has_labels && labelled.size() == cloud.size())
    labelledTableAreas(labelled, T, obs, resolution, &f);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  double resolution = 0.05;
  fs::path out = "out/real_clouds", data;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--resolution" && i + 1 < argc)
      resolution = std::atof(argv[++i]);
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a.rfind("--", 0) != 0)
      data = a;
  }
  if (data.empty() || !(resolution > 0)) {
    std::cerr << "usage: eval_real_clouds [--resolution 0.05] [--out DIR] "
                 "../shared/data/pcd_tabletop\n";
    return 2;
  }
  const std::vector<std::pair<std::string, std::string>> frames = {
      {"mosd/learn0.pcd", "boxes"},
      {"mosd/learn17.pcd", "stacked"},
      {"mosd/learn25.pcd", "occluded"},
      {"mosd/learn33.pcd", "cylindrical"},
      {"mosd/learn35.pcd", "cylindrical"},
      {"mosd/learn38.pcd", "cylindrical"},
      {"mosd/learn41.pcd", "cylindrical"},
      {"mosd/learn44.pcd", "cylindrical"},
      {"pcl_test/table_scene_mug_stereo_textured.pcd", "stereo, no labels"}};
  std::ostringstream md;
  md << "Map resolution " << resolution
     << " m. Camera pose from the RANSAC table plane (1 cm); tolerance one voxel.\n\n"
        "| frame | scene | finite points | plane inliers | camera above table m | camera "
        "pitch ° | voxel method m² | labelled table voxelised m² | ratio | labelled table "
        "hull m² | plane inliers' hull m² |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  try {
    fs::create_directories(out);
    for (const auto& [rel, kind] : frames) {
      const fs::path p = data / rel;
      if (!fs::exists(p)) {
        std::cerr << p.string() << " not found; skipped\n";
        continue;
      }
      const Frame f = evaluate(p, kind, resolution);
      md << std::fixed << "| " << f.name << " | " << f.kind << " | " << f.finite << " | "
         << f.inliers << " | " << std::setprecision(2) << f.height_m << " | "
         << std::setprecision(1) << f.tilt_deg << " | " << std::setprecision(3) << f.voxel_m2
         << " | ";
      if (std::isnan(f.labelled_voxel_m2))
        md << "— | — | — | ";
      else
        md << f.labelled_voxel_m2 << " | " << std::setprecision(2)
           << f.voxel_m2 / f.labelled_voxel_m2 << " | " << std::setprecision(3)
           << f.labelled_hull_m2 << " | ";
      md << std::setprecision(3) << f.inlier_hull_m2 << " |\n";
    }
  } catch (const Error& e) {
    std::cerr << "eval_real_clouds: error: " << e.what() << "\n";
    return 1;
  }
  std::ofstream(out / "real_clouds.md") << md.str();
  std::cout << md.str();
  return 0;
}
