// vantage render (a depth frame of a world, Kinect noise, objects on containers) and
// vantage observe (the explored mask from a point cloud, paper §4.3).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "commands.h"
#include "vantage/config/catalog.h"
#include "vantage/config/config.h"
#include "vantage/config/explored_mask.h"
#include "vantage/config/provenance.h"
#include "vantage/config/semantics.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/hash.h"
#include "vantage/core/image.h"
#include "vantage/core/npy.h"
#include "vantage/perception/depth_image.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/recognize_in_map.h"
#include "vantage/perception/replay.h"
#include "vantage/perception/segment.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/render_view.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/runtime/bundle.h"
#include "vantage/sim/evaluate.h"
#include "vantage/sim/sim.h"

namespace vantage::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json poseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {{"translation_m", {t.x(), t.y(), t.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

/// The camera and its mount, as a render's record gives them (one object).
json mountJson(const CameraMount& m) {
  json j = cameraJson(m.camera);
  j["height_m"] = m.height_m;
  j["pitch_down_deg"] = m.pitch_down_deg;
  j["floor_height_m"] = m.floor_height_m;
  return j;
}

/// A false-colour preview of a camera-frame cloud: depth through the colour map, black where
/// there is no return, and a colour bar with the depth range under the image.
Image depthPreview(const PointCloud& cloud, double min_m, double max_m) {
  const int bar = 34;
  Image img(cloud.width, cloud.height + bar, {0, 0, 0});
  for (int v = 0; v < cloud.height; ++v)
    for (int u = 0; u < cloud.width; ++u) {
      const auto& p = cloud.points[static_cast<size_t>(v) * cloud.width + u];
      if (isFinitePoint(p)) img.set(u, v, colormap((p[2] - min_m) / (max_m - min_m)));
    }
  img.fillRect(0, cloud.height, cloud.width, cloud.height + bar, {255, 255, 255});
  std::ostringstream lo, hi;
  lo << min_m << " m";
  hi << max_m << " m depth; black: no return";
  const int x0 = 10 + Image::textWidth(lo.str(), 2) + 8;
  const int x1 = std::max(x0 + 20, cloud.width - Image::textWidth(hi.str(), 2) - 18);
  img.text(10, cloud.height + 10, lo.str(), {0, 0, 0}, 2);
  for (int x = x0; x < x1; ++x)
    img.fillRect(x, cloud.height + 8, x + 1, cloud.height + 26,
                 colormap(static_cast<double>(x - x0) / (x1 - x0)));
  img.text(x1 + 8, cloud.height + 10, hi.str(), {0, 0, 0}, 2);
  return img;
}

}  // namespace

void warnIfOtherWorld(const Bundle& b, const std::string& world) {
  const std::string warning = config::otherWorldWarning(b, world);
  if (!warning.empty()) std::cerr << "vantage: warning: " << warning << "\n";
}

namespace {

struct RenderArgs {
  std::string world, pose, noise = "none", quantize = "auto", out, frame = "camera", depth_png,
                           preview, config, bundle, semantics, objects_dir, catalog;
  std::vector<std::string> objects, model_path;
  uint64_t seed = 1;
  double max_incidence_deg = 85.0, tilt_deg = 0.0;
  bool force = false;
};

/// The render options the flags ask for, checked.
RenderOptions renderOptionsOf(const RenderArgs& a) {
  RenderOptions ro;
  ro.noise.model = parseNoiseModel(a.noise);
  ro.noise.seed = a.seed;
  if (a.quantize != "auto" && a.quantize != "on" && a.quantize != "off")
    throw Error("--quantize must be auto, on or off", {});
  ro.noise.quantization.enabled =
      a.quantize == "on" || (a.quantize == "auto" && ro.noise.model != NoiseModel::kNone);
  ro.max_incidence_deg = a.max_incidence_deg;
  std::string why;
  if (!isValid(ro, &why)) throw Error(why, {"max_incidence_deg"});
  if (!(std::abs(a.tilt_deg) < 90)) throw Error("--tilt must be a finite angle within ±90°");
  if (a.frame != "camera" && a.frame != "map")
    throw Error("--frame must be camera (the optical frame, as a Kinect driver) or map");
  return ro;
}

/// The camera: the bundle's (what it was baked with), else the config's bake section on the
/// world's floor at the pose.
CameraMount renderMount(const RenderArgs& a, const World& world, const Pose2& pose,
                        std::optional<Bundle>* bundle) {
  if (!a.bundle.empty()) {
    bundle->emplace(Bundle::load(a.bundle));
    warnIfOtherWorld(**bundle, a.world);
    return (*bundle)->manifest.camera;
  }
  BakeOptions bo;
  if (!a.config.empty()) config::applyBakeConfig(a.config, &bo);
  CameraMount mount = bo.mount();
  mount.floor_height_m = worldFloorHeight(world, pose.x_m, pose.y_m);  // before the objects
  return mount;
}

/// The --object requests placed in `world` (on a container cell of the bundle when given), as
/// the record lists them.
json placeObjects(const RenderArgs& a, const std::vector<ObjectRequest>& requests,
                  const std::optional<Bundle>& bundle, const CameraMount& mount, World* world_) {
  World& world = *world_;
  json placed = json::array();
  const fs::path maps = fs::path(VANTAGE_SOURCE_DIR) / "maps";
  const ObjectCatalog catalog = config::loadCatalog(a.catalog, a.objects_dir);
  const Semantics sem =
      config::readSemantics(a.semantics.empty() ? (maps / "semantics.yaml").string() : a.semantics);
  // The placer's scene holds the world as it is now, so placements do not stack; the objects
  // added below only append to `world`.
  const ObjectPlacer placer(world, sem, mount.floor_height_m);
  std::optional<CloudObserver> cells;
  if (bundle) cells.emplace(*bundle);
  for (const auto& r : requests) {
    const CatalogObject obj = catalog.find(r.name);
    double x = r.x_m, y = r.y_m, z_expected = NAN;
    if (r.by_cell) {
      if (!bundle)
        throw Error("--object " + r.name + "@#" + std::to_string(r.cell) +
                    ": a container cell needs --bundle (the bake that numbered the cells)");
      if (r.cell >= bundle->cells())
        throw Error("--object " + r.name + "@#" + std::to_string(r.cell) + ": the bundle has " +
                    std::to_string(bundle->cells()) + " container cells (0 to " +
                    std::to_string(bundle->cells() - 1) + ")");
      const float* t = bundle->targets.as<float>() + 4 * r.cell;
      x = t[0];
      y = t[1];
      z_expected = t[2];
    }
    // A cell: its own surface, found from just above its top (a lower shelf board too).
    const PlacedObject p =
        placer.place(&world, obj, x, y, r.yaw_rad, std::isnan(z_expected) ? NAN : z_expected + 0.1);
    if (bundle) {
      const double z_top = std::isnan(z_expected) ? p.z_m : z_expected;
      if (cells->cellAt(x, y, z_top) < 0 || std::abs(p.z_m - z_top) > 2 * bundle->resolution_m)
        throw Error("--object " + r.name + " at (" + std::to_string(x) + ", " + std::to_string(y) +
                    "): not on a container cell of " + a.bundle +
                    " (the world's surface there is '" + p.support +
                    "'); was the bundle baked from a map of this world?");
    }
    placed.push_back({{"name", p.name},
                      {"class", p.cls},
                      {"on", p.support},
                      {"x_m", p.x_m},
                      {"y_m", p.y_m},
                      {"z_m", p.z_m},
                      {"yaw_rad", p.yaw_rad},
                      {"file", obj.file.empty() ? obj.primitive : obj.file.string()},
                      {"sha256", obj.file.empty() ? "" : sha256File(obj.file)}});
  }
  return placed;
}

/// The render's record (the .pcd.json beside the cloud): inputs, pose, camera, noise, objects.
json renderRecord(const RenderArgs& a, const Pose2& pose, const CameraMount& mount,
                  const RenderOptions& ro, const json& placed, const RenderedView& rv) {
  const Eigen::Isometry3d& T = rv.T_map_camera;
  const RenderedFrame& f = rv.frame;
  return {{"vantage_version", VANTAGE_VERSION},
          {"command", commandLine()},
          {"created_utc", utcNow()},
          {"world", {{"path", a.world}, {"sha256", sha256File(a.world)}}},
          {"bundle", a.bundle},
          {"frame", a.frame},
          {"robot_pose", {pose.x_m, pose.y_m, pose.yaw_rad}},
          {"tilt_deg", a.tilt_deg},
          {"camera_pose_in_map", poseJson(T)},
          {"camera", mountJson(mount)},
          {"noise",
           {{"model", noiseModelName(ro.noise.model)},
            {"seed", ro.noise.seed},
            {"disparity_quantization", ro.noise.quantization.enabled},
            {"baseline_m", ro.noise.quantization.baseline_m},
            {"focal_ir_px", ro.noise.quantization.focal_ir_px},
            {"disparity_step_px", ro.noise.quantization.step_px}}},
          {"max_incidence_deg", ro.max_incidence_deg},
          {"objects", placed},
          {"pixels",
           {{"rays", f.rays},
            {"returns", f.returns},
            {"grazing", f.grazing},
            {"out_of_range", f.out_of_range}}}};
}

/// The cloud, its record, and the depth PNG and preview when asked for, all or none.
void writeRenderOutputs(const RenderArgs& a, const PointCloud& cloud, const json& record,
                        const RenderedFrame& f, const CameraMount& mount) {
  const fs::path out(a.out), sidecar(a.out + ".json");
  AtomicOutputs outs(a.force);
  outs.file(
      out, [&](const fs::path& tmp) { writePcd(tmp, cloud); }, file_kind::kPcd);
  outs.file(
      sidecar,
      [&](const fs::path& tmp) {
        std::ofstream f(tmp);
        f << record.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        if (!f.flush()) throw Error(sidecar.string() + ": cannot be written (disk full?)");
      },
      file_kind::kRecord);
  if (!a.depth_png.empty())
    outs.file(
        a.depth_png,
        [&](const fs::path& tmp) {
          std::vector<uint16_t> mm(f.cloud.points.size(), 0);  // 0 = no return (ROS convention)
          for (size_t i = 0; i < mm.size(); ++i)
            if (isFinitePoint(f.cloud.points[i]))
              mm[i] = static_cast<uint16_t>(
                  std::lround(std::min(65.535f, f.cloud.points[i][2]) * 1000));
          writeGrayPng(tmp, f.cloud.width, f.cloud.height, mm, true);
        },
        file_kind::kPng);
  if (!a.preview.empty())
    outs.file(
        a.preview,
        [&](const fs::path& tmp) {
          depthPreview(f.cloud, mount.camera.min_range_m, mount.camera.max_range_m).writePng(tmp);
        },
        file_kind::kPng);
  outs.commit();
}

int runRender(const RenderArgs& a) {
  // Everything the command line says is checked before anything is loaded.
  const Pose2 pose = parsePoseArg(a.pose, "--pose", false);
  const RenderOptions ro = renderOptionsOf(a);
  std::vector<ObjectRequest> requests;
  for (const auto& o : a.objects) requests.push_back(parseObjectRequest(o));
  const fs::path out(a.out), sidecar(a.out + ".json");
  checkFileOutput(out, a.force, file_kind::kPcd);
  checkFileOutput(sidecar, a.force, file_kind::kRecord);
  if (!a.depth_png.empty()) checkFileOutput(a.depth_png, a.force, file_kind::kPng);
  if (!a.preview.empty()) checkFileOutput(a.preview, a.force, file_kind::kPng);

  SdfOptions sdf;
  for (const auto& p : a.model_path) sdf.model_path.emplace_back(p);
  World world = loadWorld(a.world, sdf);
  ViewRequest view;
  view.pose = pose;
  view.tilt_deg = a.tilt_deg;
  view.render = ro;
  CameraMount level;  // the pose checked before the objects are placed, the tilt on its mount
  level.pitch_down_deg = 0;
  checkViewRequest(world, level, view);
  std::optional<Bundle> bundle;
  const CameraMount mount = renderMount(a, world, pose, &bundle);
  const json placed =
      requests.empty() ? json::array() : placeObjects(a, requests, bundle, mount, &world);
  const DepthRenderer renderer(world);
  const RenderedView rv = renderView(renderer, world, mount, view);
  const RenderedFrame& f = rv.frame;
  const PointCloud cloud = a.frame == "map" ? toMapFrame(f.cloud, rv.T_map_camera) : f.cloud;
  writeRenderOutputs(a, cloud, renderRecord(a, pose, mount, ro, placed, rv), f, mount);
  std::cout << "rendered " << f.returns << " of " << f.rays << " pixels (" << f.grazing
            << " grazing, " << f.out_of_range << " out of range), noise "
            << noiseModelName(ro.noise.model) << ", " << placed.size() << " objects; wrote "
            << out.string() << " and " << sidecar.string() << "\n";
  return 0;
}

struct ObserveArgs {
  std::string bundle, cloud, pose, explored, write_explored, plot;
  std::string depth, intrinsics, camera_pose;  ///< a depth image instead of a cloud
  double depth_scale = 0;
  double tolerance_m = 0, tilt_deg = 0;
  int min_points = 1;
  bool all_depths = false, force = false;
};

/// The plot of what the frame showed (the robot as the camera's position and heading in the map,
/// S = T_map_cloud), to be written with the other outputs.
void addObservationPlot(const ObserveArgs& a, const Bundle& b, const Eigen::Isometry3d& S,
                        const std::optional<Pose2>& pose, const Observation& o,
                        const std::vector<uint8_t>& before, AtomicOutputs* outs) {
  const Eigen::Vector3d f = S.linear().col(2);
  const Pose2 robot =
      pose ? *pose : Pose2{S.translation().x(), S.translation().y(), std::atan2(f.y(), f.x())};
  std::ostringstream title;
  title << fs::path(a.cloud.empty() ? a.depth : a.cloud).filename().string() << ": "
        << o.new_cells.size() << " new cells (" << o.new_area_m2 << " m2)";
  outs->file(
      a.plot,
      [&b, &o, before, robot, t = title.str()](const fs::path& tmp) {
        sim::plotObservation(b, before, o.seen_cells, robot, t, tmp.string());
      },
      file_kind::kPng);
}

/// What `vantage observe` prints: the new and seen cells, the mask's area after the frame, why
/// points were not used.
json observationJson(const Observation& o, const std::vector<uint8_t>& explored, const Bundle& b,
                     double tolerance_m, bool camera_frame) {
  int64_t explored_count = 0;
  for (const uint8_t e : explored) explored_count += e;
  return {{"new_area_m2", o.new_area_m2},
          {"new_cells", o.new_cells.size()},
          {"seen_cells", o.seen_cells.size()},
          {"explored_m2", explored_count * b.cellArea()},
          {"total_m2", b.cells() * b.cellArea()},
          {"height_tolerance_m", tolerance_m},
          {"points",
           {{"total", o.points},
            {"used", o.used},
            {"non_finite", o.non_finite},
            {"out_of_range", o.out_of_range},
            {"off_map", o.off_map},
            {"off_container", o.off_container}}},
          {"cloud_frame", camera_frame ? "camera" : "map"},
          {"warnings", o.warnings}};
}

/// A robot pose given with a bundle must lie on its map.
void checkPoseOnMap(const Pose2& pose, const std::string& text, const Bundle& b,
                    const std::string& bundle) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || b.cellAt(pose.x_m, pose.y_m) < 0)
    throw Error("--pose " + text + " is off the map of " + bundle + " (x " +
                std::to_string(b.origin_x_m) + " to " +
                std::to_string(b.origin_x_m + b.grid_width * b.stride_m) + ", y " +
                std::to_string(b.origin_y_m) + " to " +
                std::to_string(b.origin_y_m + b.grid_height * b.stride_m) + " m)");
}

/// --depth with its --intrinsics, --depth-scale and --camera-pose, each checked: the cloud the
/// image gives, in the camera frame, and the camera's pose in the map (*T_map_camera).
PointCloud observeDepthInput(const ObserveArgs& a, Eigen::Isometry3d* T_map_camera) {
  std::vector<double> k, q;
  if (a.intrinsics.empty() || !parseNumberList(a.intrinsics, &k) || k.size() != 4)
    throw Error("--depth needs --intrinsics FX,FY,CX,CY (pixels; fx, fy > 0), got '" +
                a.intrinsics + "'");
  if (!(a.depth_scale > 0 && a.depth_scale < 1e7))
    throw Error(
        "--depth needs --depth-scale, the image's units per metre (5000 for TUM, 1000 "
        "for millimetres as ROS and vantage render --depth-png write)");
  if (a.camera_pose.empty() || !parseNumberList(a.camera_pose, &q) || q.size() != 7)
    throw Error(
        "--depth needs --camera-pose TX,TY,TZ,QX,QY,QZ,QW (the optical frame in the map, "
        "TUM's convention), got '" +
        a.camera_pose + "'");
  try {
    *T_map_camera = poseFromTum({q[0], q[1], q[2], q[3], q[4], q[5], q[6]});
  } catch (const Error& e) {
    throw Error(std::string("--camera-pose: ") + e.what());
  }
  return readDepthCloud(a.depth, {k[0], k[1], k[2], k[3]}, a.depth_scale);
}

int runObserve(const ObserveArgs& a) {
  std::optional<Pose2> pose;
  if (a.cloud.empty() == a.depth.empty())
    throw Error("observe needs --cloud FRAME.pcd or --depth FRAME.png (one of them)");
  if (!a.depth.empty() && !a.pose.empty())
    throw Error(
        "--depth places the camera with --camera-pose (the optical frame in the map); "
        "--pose is for a camera-frame --cloud");
  if (a.depth.empty() && (!a.intrinsics.empty() || !a.camera_pose.empty() || a.depth_scale != 0))
    throw Error("--intrinsics, --depth-scale and --camera-pose go with --depth");
  if (!a.depth.empty() && a.tilt_deg != 0)
    throw Error("--tilt goes with --pose; --camera-pose gives the camera's whole orientation");
  if (!a.pose.empty()) pose = parsePoseArg(a.pose, "--pose", false);
  if (!(std::abs(a.tilt_deg) < 90)) throw Error("--tilt must be a finite angle within ±90°");
  const Bundle b = Bundle::load(a.bundle);
  if (pose) checkPoseOnMap(*pose, a.pose, b, a.bundle);
  ObserveOptions oo;
  oo.height_tolerance_m = a.tolerance_m;
  oo.min_points_per_cell = a.min_points;
  oo.clip_to_depth_range = !a.all_depths;
  const CloudObserver observer(b, oo);
  std::vector<uint8_t> explored(static_cast<size_t>(b.cells()), 0);
  if (!a.explored.empty()) explored = config::readExploredMask(a.explored, b);
  config::checkMaskOutput(a.write_explored, b, a.force, a.explored);
  if (!a.plot.empty()) checkFileOutput(a.plot, a.force, file_kind::kPng);
  Eigen::Isometry3d T_depth = Eigen::Isometry3d::Identity();
  PointCloud cloud = a.depth.empty() ? readPcd(a.cloud) : observeDepthInput(a, &T_depth);
  const std::string& input = a.depth.empty() ? a.cloud : a.depth;
  const bool registered = !cloud.sensor_pose.isApprox(Eigen::Isometry3d::Identity());
  std::vector<std::string> notes;
  if (pose && registered) {
    // --pose says the cloud is in the camera frame; a VIEWPOINT there is a writer's quirk (some
    // datasets store a 180° turn about x), not a pose to compose with.
    notes.push_back(
        "the cloud's VIEWPOINT is not identity; ignored, since --pose says the cloud "
        "is in the camera frame");
    cloud.sensor_pose = Eigen::Isometry3d::Identity();
  }
  Eigen::Isometry3d T = T_depth;
  if (pose)
    T = b.manifest.camera.cameraInMap(*pose, a.tilt_deg);
  else if (!registered && a.depth.empty())
    throw Error(a.cloud +
                    ": the cloud is in the camera frame (VIEWPOINT is identity); give the robot's "
                    "--pose X,Y,YAW so it can be put into the map",
                {});
  Observation o = observer.observe(cloud, T, explored);
  if (!o.problem.empty()) throw Error(input + ": " + o.problem);
  o.warnings.insert(o.warnings.begin(), notes.begin(), notes.end());
  AtomicOutputs outs(true);  // the mask and the plot appear together or not at all
  if (!a.plot.empty()) addObservationPlot(a, b, T * cloud.sensor_pose, pose, o, explored, &outs);
  for (const int32_t c : o.new_cells) explored[static_cast<size_t>(c)] = 1;
  json j =
      observationJson(o, explored, b, observer.toleranceM(), pose.has_value() || !a.depth.empty());
  if (!a.depth.empty())
    j["depth"] = {{"image", a.depth},
                  {"intrinsics", a.intrinsics},
                  {"depth_scale", a.depth_scale},
                  {"camera_pose", a.camera_pose}};
  if (!a.write_explored.empty()) {
    config::stageExploredMask(&outs, a.write_explored, b, explored, outputRecord());
    j["wrote_explored"] = a.write_explored;
  }
  outs.commit();
  for (const auto& w : o.warnings) std::cerr << "vantage: warning: " << w << "\n";
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return 0;
}

struct RecognizeArgs {
  std::vector<std::string> clouds;
  std::string models, pose, bundle, labels, find, accumulate = "pixel";
  double plane_threshold_m = 0.01, cluster_tolerance_m = 0.01, tilt_deg = 0, unknown_distance = -1,
         accumulate_voxel_m = 0.003;
  int min_points = 150, k = 0, supports = 1;
  bool force = false;
};

/// The segmentation the flags ask for, checked with the other flags before anything is read.
SegmentOptions recognizeOptionsOf(const RecognizeArgs& a) {
  if (a.pose.empty() != a.bundle.empty())
    throw Error("--pose and --bundle go together: the pose puts the camera in the bundle's map");
  if (!(std::abs(a.tilt_deg) < 90)) throw Error("--tilt must be a finite angle within ±90°");
  if (a.k < 0 || a.k > 1000) throw Error("-k must be in 1..1000 (0: the store's K)");
  if (a.accumulate != "pixel" && a.accumulate != "voxel")
    throw Error("--accumulate must be pixel (per-pixel mean) or voxel (voxel-downsampled)");
  SegmentOptions so;
  so.plane_threshold_m = a.plane_threshold_m;
  so.cluster_tolerance_m = a.cluster_tolerance_m;
  so.min_cluster_points = a.min_points;
  so.max_supports = a.supports;
  std::string why;
  if (!so.isValid(&why)) throw Error(why);
  return so;
}

/// A cloud's size as a person reads it: 640 × 480 (organized) or 1234 points.
std::string sizeText(const PointCloud& c) {
  return c.organized() ? std::to_string(c.width) + " × " + std::to_string(c.height) + " (organized)"
                       : std::to_string(c.size()) + " points (unorganized)";
}

/// Refuses a cloud whose points lie, at the median, farther from its sensor than any depth camera
/// sees (50 m): a cloud written in millimetres. (observe says the same against its camera's range.)
void checkMetres(const PointCloud& cloud, const std::string& path) {
  std::vector<double> d;
  const Eigen::Vector3d o = cloud.sensor_pose.translation();
  for (size_t i = 0; i < cloud.points.size(); i += std::max<size_t>(1, cloud.points.size() / 4096))
    if (const auto& p = cloud.points[i]; isFinitePoint(p))
      d.push_back((Eigen::Vector3d(p[0], p[1], p[2]) - o).norm());
  if (d.empty()) return;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double median = d[d.size() / 2];
  if (median > 50)
    throw Error(path + ": its points lie a median " + std::to_string(static_cast<int64_t>(median)) +
                " m from the camera; is the cloud in millimetres? PCD is in metres");
}

/// The clouds read, checked, and merged into one when there are several (from one pose).
PointCloud recognizeInput(const RecognizeArgs& a, bool known_pose) {
  std::vector<PointCloud> frames;
  for (const auto& path : a.clouds) {
    PointCloud cloud = readPcd(path);
    if (cloud.size() == 0) throw Error(path + ": the cloud is empty");
    if (cloud.finiteCount() == 0) throw Error(path + ": every point of the cloud is NaN");
    if (known_pose && !cloud.sensor_pose.isApprox(Eigen::Isometry3d::Identity()))
      cloud.sensor_pose = Eigen::Isometry3d::Identity();  // --pose: the camera frame (see observe)
    if (!frames.empty() && !cloud.sensor_pose.isApprox(frames.front().sensor_pose, 1e-6))
      throw Error(path + ": its VIEWPOINT differs from " + a.clouds.front() +
                  "'s; frames are merged only when taken from one pose");
    checkMetres(cloud, path);
    if (!frames.empty() && a.accumulate == "pixel" &&
        (cloud.width != frames.front().width || cloud.height != frames.front().height ||
         !cloud.organized()))
      throw Error(path + " is " + sizeText(cloud) + ", " + a.clouds.front() + " " +
                  sizeText(frames.front()) +
                  ": a per-pixel mean needs organized frames of one size; give --accumulate voxel "
                  "to merge other clouds");
    frames.push_back(std::move(cloud));
  }
  if (frames.size() > 1 && !a.labels.empty())
    throw Error("--labels labels the points of one cloud; give one cloud, or no --labels");
  return frames.size() == 1 ? std::move(frames.front())
                            : accumulateFrames(frames,
                                               a.accumulate == "pixel" ? Accumulation::kPixelMean
                                                                       : Accumulation::kVoxel,
                                               a.accumulate_voxel_m);
}

/// Cluster i as `vantage recognize` prints it; `found` set when it is the wanted class.
json clusterJson(const MapRecognition& r, size_t i, bool known_pose, bool with_store,
                 const std::optional<int32_t>& wanted, bool* found) {
  const TabletopSegmentation& s = r.segmentation;
  const Eigen::Vector3d& c = r.centroids[i];
  json j = {{"id", i + 1},
            {"points", s.clusters[i].size()},
            {"support", s.cluster_support.empty() ? 0 : s.cluster_support[i]},
            {"class", nullptr},
            {"centroid_camera_m", {c.x(), c.y(), c.z()}}};
  if (known_pose) {
    const Eigen::Vector3d& m = r.centroids_map[i];
    j["centroid_map_m"] = {m.x(), m.y(), m.z()};
  }
  if (!with_store) return j;
  const RecognizedCluster& rc = r.clusters[i];
  if (!rc.has_signature) {
    j["class"] = "unknown";
    j["why"] = "too few points for a signature";
    return j;
  }
  const Classification& cl = rc.classification;
  json votes = json::object();
  for (const auto& [cls, n] : cl.votes_by_class) votes[cls] = n;
  j["class"] = cl.cls;
  j["votes"] = votes;
  j["nearest_distance"] = cl.nearest_distance;
  if (cl.unknown) j["nearest_class"] = cl.votes_by_class.empty() ? "" : cl.votes_by_class[0].first;
  *found |= wanted && !cl.unknown && cl.label == *wanted;
  return j;
}

void writeLabels(const RecognizeArgs& a, const PointCloud& cloud, const TabletopSegmentation& s) {
  std::vector<uint32_t> labels(cloud.size(), 0);
  for (size_t i = 0; i < labels.size(); ++i)
    labels[i] = s.label[i] > 0 ? static_cast<uint32_t>(s.label[i]) : 0;
  writeAtomically(
      a.labels,
      [&](const fs::path& tmp) { writePcd(tmp, cloud, PcdEncoding::kBinaryCompressed, &labels); },
      a.force, file_kind::kPcd);
}

int runRecognize(const RecognizeArgs& a) {
  const SegmentOptions so = recognizeOptionsOf(a);
  std::optional<Pose2> pose;
  if (!a.pose.empty()) pose = parsePoseArg(a.pose, "--pose", false);
  if (!a.labels.empty()) checkFileOutput(a.labels, a.force, file_kind::kPcd);
  if (a.models.empty() && (a.k != 0 || a.unknown_distance >= 0))
    throw Error(std::string(a.k != 0 ? "-k" : "--unknown-distance") +
                " needs --models (the store whose signatures vote); without it recognize only "
                "segments");
  std::optional<ModelStore> store;
  if (!a.models.empty()) store.emplace(ModelStore::load(a.models));
  std::optional<int32_t> wanted;
  if (!a.find.empty()) {
    if (!store) throw Error("--find " + a.find + " needs --models (the store that knows it)");
    wanted = store->classIndex(a.find);
  }
  std::optional<Bundle> bundle;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (pose) {
    bundle.emplace(Bundle::load(a.bundle));
    checkPoseOnMap(*pose, a.pose, *bundle, a.bundle);
    T = bundle->manifest.camera.cameraInMap(*pose, a.tilt_deg);
  }
  const PointCloud cloud = recognizeInput(a, pose.has_value());
  const std::string& name = a.clouds.front();
  const auto t0 = std::chrono::steady_clock::now();
  MapRecognitionOptions mo;
  mo.segment = so;  // with a known pose the support is horizontal, at a container's height
  mo.k = store ? (a.k > 0 ? a.k : store->info().k) : 0;
  mo.unknown_distance = a.unknown_distance;
  MapRecognition r =
      recognizeInMap(cloud, T, bundle ? &*bundle : nullptr, store ? &*store : nullptr, mo);
  const TabletopSegmentation& s = r.segmentation;
  if (!s.plane_found)
    throw Error(name + ": " + s.problem + "; recognition needs the support (a table top) in view");
  json clusters = json::array();
  bool found = false;
  for (size_t i = 0; i < s.clusters.size(); ++i)
    clusters.push_back(clusterJson(r, i, pose.has_value(), store.has_value(), wanted, &found));
  json seconds = s.seconds;
  seconds["describe"] = r.seconds["describe"];
  seconds["match"] = r.seconds["match"];
  seconds["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json out = {{"cloud", a.clouds.size() == 1 ? json(name) : json(a.clouds)},
              {"frames", a.clouds.size()},
              {"models", store ? json(a.models) : json(nullptr)},
              {"plane",
               {{"coefficients_camera", s.plane},
                {"inliers", s.plane_inliers},
                {"height_above_floor_m", pose ? json(T.translation().z() - s.plane[3] -
                                                     bundle->manifest.camera.floor_height_m)
                                              : json(nullptr)}}},
              {"points_above_plane", s.above_plane},
              {"clusters", clusters},
              {"seconds", seconds}};
  if (store) {
    out["k"] = mo.k;
    out["unknown_distance"] =
        a.unknown_distance >= 0 ? a.unknown_distance : store->info().unknown_distance;
  } else {
    out["note"] = "segmentation only: no model store given, so no cluster has a class";
  }
  if (wanted) out["found"] = {{"class", a.find}, {"found", found}};
  if (!a.labels.empty()) writeLabels(a, cloud, s);
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return wanted && !found ? 4 : 0;
}

}  // namespace

Run addRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* c = app.add_subcommand(
      "render",
      "Render the depth camera's frame of a world from a pose (Embree against the world's "
      "triangles), with objects on containers and a Kinect noise model: an organized PCD.");
  c->add_option("world", a->world, "world file (.yaml scene, .world/.sdf Gazebo)")->required();
  c->add_option("--pose", a->pose, "robot pose X,Y,YAW (m, m, rad)")->required();
  c->add_option("-o,--output", a->out, "output PCD (binary_compressed); its record is OUT.json")
      ->required();
  c->add_option("--object", a->objects,
                "place an object: NAME@X,Y[,YAW] or NAME@#CELL[,YAW] (with --bundle); NAME from "
                "maps/objects.yaml or box:LxWxH, cylinder:RxH, sphere:R (repeatable)");
  c->add_option("--noise", a->noise, "none (default), nguyen2012 or khoshelham2012");
  c->add_option("--quantize", a->quantize,
                "Kinect disparity quantisation: auto (on with noise, default), on, off");
  c->add_option("--seed", a->seed, "noise seed (default 1)")->check(seedValidator());
  c->add_option("--frame", a->frame,
                "camera (optical frame, VIEWPOINT identity; default) or map (VIEWPOINT = pose)");
  c->add_option("--depth-png", a->depth_png, "also write a 16-bit depth PNG in mm (0 = none)");
  c->add_option("--preview", a->preview, "also write a false-colour depth preview PNG");
  c->add_option("--config", a->config, "the camera from this config's bake: section");
  c->add_option("--bundle", a->bundle, "the camera (and container cells) of this bake bundle");
  c->add_option("--semantics", a->semantics, "container classes (default maps/semantics.yaml)");
  c->add_option("--objects-dir", a->objects_dir,
                "folder of the object meshes (default ../shared/data/objects, or "
                "$VANTAGE_OBJECTS_DIR)");
  c->add_option("--catalog", a->catalog, "object catalogue (default maps/objects.yaml)");
  c->add_option("--max-incidence", a->max_incidence_deg,
                "no return beyond this angle from the surface normal (deg, default 85)");
  c->add_option("--tilt", a->tilt_deg, "extra camera tilt down (deg, default 0)");
  c->add_option("--model-path", a->model_path, "folders with Gazebo models (model://NAME)")
      ->delimiter(',')
      ->check(folderValidator());
  c->add_flag("--force", a->force, "replace existing outputs");
  return [a]() { return runRender(*a); };
}

Run addRecognizeCommand(CLI::App& app) {
  auto a = std::make_shared<RecognizeArgs>();
  CLI::App* c = app.add_subcommand(
      "recognize",
      "Segment a cloud into the objects on its support plane and, with --models, classify each "
      "by VFH and a K-NN vote over a trained model store (paper §5); prints JSON.");
  c->add_option("cloud", a->clouds,
                "point cloud (PCD), camera frame; several: frames from one pose, merged")
      ->required();
  c->add_option("--models", a->models, "model store (vantage train); without: segment only");
  c->add_option("-k", a->k, "neighbours that vote (default: the store's K)")
      ->check(CLI::Range(1, 1 << 20));
  c->add_option("--unknown-distance", a->unknown_distance,
                "nearest χ² distance beyond which a cluster is unknown (default: the store's)")
      ->check(CLI::Validator(
          [](std::string& v) {
            double d = NAN;
            try {
              size_t used = 0;
              d = std::stod(v, &used);
              if (used != v.size()) d = NAN;
            } catch (const std::exception&) {
            }
            return std::isfinite(d) && d >= 0 ? std::string()
                                              : std::string("must be a finite distance >= 0");
          },
          "DISTANCE"));
  c->add_option("--find", a->find,
                "the class searched for: exit status 4 when no cluster is recognised as it");
  c->add_option("--pose", a->pose,
                "robot pose X,Y,YAW (with --bundle): horizontal support, map "
                "coordinates for the clusters");
  c->add_option("--bundle", a->bundle, "bake bundle (its camera and container heights)");
  c->add_option("--tilt", a->tilt_deg, "extra camera tilt down (deg, default 0)");
  c->add_option("--labels", a->labels,
                "write the cloud with a label field: each point's cluster id (0: none)");
  c->add_option("--plane-threshold", a->plane_threshold_m, "RANSAC inlier band (m, default 0.01)");
  c->add_option("--cluster-tolerance", a->cluster_tolerance_m,
                "cluster distance at 1 m depth (m, default 0.01)");
  c->add_option("--min-points", a->min_points, "smallest cluster (points, default 150)");
  c->add_option("--supports", a->supports,
                "support planes to segment, largest first (default 1; e.g. 3 with two tables "
                "in view)");
  c->add_option("--accumulate", a->accumulate,
                "how several clouds merge: pixel (per-pixel mean of organized frames; default) or "
                "voxel");
  c->add_option("--accumulate-voxel", a->accumulate_voxel_m,
                "voxel of merged frames (m, default 0.003)");
  c->add_flag("--force", a->force, "replace an existing --labels file");
  return [a]() { return runRecognize(*a); };
}

struct ReplayArgs {
  std::string bundle, tum, intrinsics = "517.3,516.5,318.6,255.3", plot, write_explored;
  std::string models, find;
  double depth_scale = 5000, max_dt_s = 0.02;
  int every = 1, k = 0;
  bool json = false, force = false;
};

/// Explored area over the replay, as the fraction of the container area it covers.
void addReplayPlot(const ReplayArgs& a, const Bundle& b, const std::vector<double>& t_s,
                   const std::vector<double>& explored_m2, AtomicOutputs* outs) {
  std::vector<double> fraction;
  for (const double m2 : explored_m2) fraction.push_back(m2 / (b.cells() * b.cellArea()));
  std::ostringstream title;
  title << "replay " << fs::path(a.tum).filename().string() << ": "
        << (explored_m2.empty() ? 0.0 : explored_m2.back()) << " of " << b.cells() * b.cellArea()
        << " m2 explored";
  outs->file(
      a.plot,
      [t = title.str(), t_s, fraction](const fs::path& tmp) {
        sim::plotFindCurves(t, t_s, {{"explored fraction of the container area", fraction}},
                            tmp.string());
      },
      file_kind::kPng);
}

int runReplay(const ReplayArgs& a) {
  std::vector<double> k;
  if (!parseNumberList(a.intrinsics, &k) || k.size() != 4)
    throw Error("--intrinsics must be FX,FY,CX,CY (pixels), got '" + a.intrinsics + "'");
  ReplayOptions ro;
  ro.intrinsics = {k[0], k[1], k[2], k[3]};
  ro.units_per_m = a.depth_scale;
  ro.max_dt_s = a.max_dt_s;
  ro.every = a.every;
  if (a.models.empty() && (!a.find.empty() || a.k != 0))
    throw Error(std::string(a.k != 0 ? "-k" : "--find " + a.find) +
                " needs --models (the model store that recognises the frames: vantage train)");
  if (const std::string why = ro.problem(); !why.empty())
    throw Error(why, {"units_per_m", "max_dt_s", "every"});
  const Bundle b = Bundle::load(a.bundle);
  std::optional<ModelStore> store;
  if (!a.models.empty()) {
    store.emplace(ModelStore::load(a.models));
    if (!a.find.empty()) store->classIndex(a.find);  // a class it knows, before the frames
    ro.store = &*store;
    ro.find = a.find;
    ro.recognition.k = a.k;
  }
  config::checkMaskOutput(a.write_explored, b, a.force);
  if (!a.plot.empty()) checkFileOutput(a.plot, a.force, file_kind::kPng);
  const TumSequence seq = readTumSequence(a.tum);
  int64_t shown = 0;
  const ReplayResult r = replayTum(b, seq, ro, [&](size_t done, size_t total, double m2) {
    if (!a.json && ++shown % 20 == 0)
      std::cerr << "replay: " << done << " of " << total << " frames, " << m2 << " m2 explored\n";
  });
  std::vector<double> t_s, explored_m2;
  json frames = json::array();
  for (const ReplayFrame& f : r.frames) {
    json j = {{"timestamp", f.t},
              {"depth", fs::relative(f.depth, a.tum).string()},
              {"pose", f.pose},
              {"pose_dt_s", f.pose_dt_s}};
    if (!f.used) {
      j["skipped"] = "no ground-truth pose within --max-dt";
    } else {
      j["new_cells"] = f.new_cells;
      j["points_on_containers"] = f.points_on_containers;
      if (!f.problem.empty()) j["problem"] = f.problem;
      j["ms"] = f.ms;
      if (store) {
        json d = json::array();
        for (const ReplayFrame::Detection& x : f.detections)
          d.push_back({{"class", x.classification.cls},
                       {"unknown", x.classification.unknown},
                       {"votes", x.classification.votes},
                       {"k", x.classification.k},
                       {"nearest_distance", x.classification.nearest_distance},
                       {"position", {x.position_map.x(), x.position_map.y(), x.position_map.z()}},
                       {"points", x.points}});
        j["detections"] = d;
        j["recognition_ms"] = f.recognition_ms;
      }
      t_s.push_back(f.t - seq.frames.front().t);
      explored_m2.push_back(f.explored_m2);
    }
    frames.push_back(j);
  }
  AtomicOutputs outs(true);
  if (!a.plot.empty()) addReplayPlot(a, b, t_s, explored_m2, &outs);
  if (!a.write_explored.empty())
    config::stageExploredMask(&outs, a.write_explored, b, r.explored, outputRecord());
  outs.commit();
  std::vector<int32_t> cells;
  for (size_t c = 0; c < r.explored.size(); ++c)
    if (r.explored[c]) cells.push_back(static_cast<int32_t>(c));
  // --find: where and when the class was first recognised (the replay stopped there).
  json found = nullptr;
  std::string found_text;
  if (r.found_frame >= 0) {
    const ReplayFrame& f = r.frames[static_cast<size_t>(r.found_frame)];
    const int32_t label = store->classIndex(a.find);
    for (const ReplayFrame::Detection& x : f.detections)
      if (!x.classification.unknown && x.classification.label == label) {
        const double t = f.t - seq.frames.front().t;
        found = {{"class", a.find},
                 {"frame", r.found_frame},
                 {"timestamp", f.t},
                 {"t_s", t},
                 {"position", {x.position_map.x(), x.position_map.y(), x.position_map.z()}},
                 {"votes", x.classification.votes}};
        std::ostringstream o;
        o << "; found the " << a.find << " at (" << x.position_map.x() << ", " << x.position_map.y()
          << ", " << x.position_map.z() << ") in frame " << r.found_frame << ", " << t
          << " s into the sequence (the replay stopped there)";
        found_text = o.str();
        break;
      }
  } else if (!a.find.empty()) {
    found_text = "; no " + a.find + " recognised in any frame";
  }
  if (a.json) {
    json j = outputRecord();
    j["bundle"] = a.bundle;
    j["tum"] = a.tum;
    j["intrinsics"] = a.intrinsics;
    j["depth_scale"] = a.depth_scale;
    j["max_dt_s"] = a.max_dt_s;
    j["frames"] = frames;
    j["frames_used"] = r.used;
    j["frames_skipped"] = r.skipped;
    j["largest_pose_dt_s"] = r.largest_dt_s;
    if (store) {
      j["models"] = a.models;
      j["find"] = a.find.empty() ? json(nullptr) : json(a.find);
      j["found"] = found;
    }
    j["explored_cells"] = cells;
    j["explored_m2"] = static_cast<double>(cells.size()) * b.cellArea();
    j["total_m2"] = b.cells() * b.cellArea();
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << "replayed " << r.used << " of " << seq.frames.size() << " frames of " << a.tum
              << " (" << r.skipped << " without a pose within " << a.max_dt_s
              << " s; the largest offset used " << r.largest_dt_s << " s): " << cells.size()
              << " container cells explored, " << cells.size() * b.cellArea() << " of "
              << b.cells() * b.cellArea() << " m2" << found_text << "\n";
  }
  return 0;
}

Run addReplayCommand(CLI::App& app) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* c = app.add_subcommand(
      "replay",
      "Observe every frame of a recorded depth sequence (TUM RGB-D format: depth.txt, "
      "groundtruth.txt, 16-bit depth PNGs) on a bundle of the same map frame: the explored area "
      "over time.");
  c->add_option("bundle", a->bundle, "bake bundle folder (of a map in the sequence's frame)")
      ->required();
  c->add_option("--tum", a->tum, "the sequence's folder")->required()->check(folderValidator());
  c->add_option("--intrinsics", a->intrinsics, "FX,FY,CX,CY (default TUM fr1's Kinect)");
  c->add_option("--depth-scale", a->depth_scale, "image units per metre (default 5000, TUM's)");
  c->add_option("--max-dt", a->max_dt_s,
                "the largest time between a frame and its nearest pose (s, default 0.02)");
  c->add_option("--every", a->every, "observe every Nth frame (default 1)");
  c->add_option("--plot", a->plot, "the explored area over time (PNG)");
  c->add_option("--write-explored", a->write_explored, "write the mask after the last frame");
  c->add_flag("--json", a->json,
              "print one JSON object: a record per frame and the explored cells' indices");
  c->add_option("--models", a->models,
                "model store (vantage train): every frame recognised too, detections recorded")
      ->check(folderValidator());
  c->add_option("--find", a->find,
                "a class of --models: stop at the first frame that shows it, and say where");
  c->add_option("-k", a->k, "neighbours that vote (default: the store's K)")
      ->check(CLI::Range(1, 1 << 20));
  c->add_flag("--force", a->force, "replace an existing --plot or mask");
  return [a]() { return runReplay(*a); };
}

Run addObserveCommand(CLI::App& app) {
  auto a = std::make_shared<ObserveArgs>();
  CLI::App* c = app.add_subcommand(
      "observe",
      "Mark the container cells a point cloud shows as explored (paper §4.3) and print the newly "
      "explored area as JSON.");
  c->add_option("bundle", a->bundle, "bake bundle folder")->required();
  c->add_option("--cloud", a->cloud, "point cloud (PCD: ascii, binary or binary_compressed)");
  c->add_option("--depth", a->depth,
                "a depth image instead (16-bit PNG, 0 = no return), with the three options below");
  c->add_option("--intrinsics", a->intrinsics, "of --depth: FX,FY,CX,CY (pixels)");
  c->add_option("--depth-scale", a->depth_scale,
                "of --depth: image units per metre (5000 TUM, 1000 millimetres)");
  c->add_option("--camera-pose", a->camera_pose,
                "of --depth: TX,TY,TZ,QX,QY,QZ,QW, the camera's optical frame in the map (TUM's "
                "ground truth)");
  c->add_option("--pose", a->pose,
                "robot pose X,Y,YAW of a camera-frame cloud (omit for a cloud in the map frame)");
  c->add_option("--tilt", a->tilt_deg, "extra camera tilt down (deg, default 0)");
  c->add_option("--explored", a->explored, "explored mask before (.npy uint8 per cell)");
  c->add_option("--write-explored", a->write_explored, "write the mask after this frame");
  c->add_option("--tolerance", a->tolerance_m,
                "height tolerance to a container top (m; default one voxel)");
  c->add_option("--min-points", a->min_points, "points a cell needs (default 1)");
  c->add_flag("--all-depths", a->all_depths, "count points outside the camera's depth range too");
  c->add_option("--plot", a->plot,
                "write the observed cells over the potential location map (PNG)");
  c->add_flag("--force", a->force,
              "replace an existing --plot, or a --write-explored file that is not a mask");
  return [a]() { return runObserve(*a); };
}

}  // namespace vantage::cli
