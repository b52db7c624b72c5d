// The vantage Python module's native part (_vantage): the bundle with its arrays as read-only
// numpy views of the memory-mapped files, the search (next view, observation from clouds), the
// bake and the depth camera. The Python package (python/vantage/__init__.py) checks the arrays
// callers pass and builds the scipy matrix; everything here goes through the same library calls
// as the command line.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "vantage/config/config.h"
#include "vantage/config/semantics.h"
#include "vantage/core/error.h"
#include "vantage/core/npy.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/pcd.h"
#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/render_view.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/precompute/world.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/plan.h"
#include "vantage/runtime/robot_profile.h"
#include "vantage/runtime/search.h"
#include "vantage/runtime/session.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace vantage::python {

namespace fs = std::filesystem;

template <typename T>
using RoArray = nb::ndarray<nb::numpy, const T>;
template <typename T>
using OwnedArray = nb::ndarray<nb::numpy, T>;

/// A read-only view of a mapped .npy; the caller's rv_policy::reference_internal makes the
/// Python object that holds the mapping its owner.
template <typename T>
RoArray<T> view(const MappedNpy& a) {
  std::vector<size_t> shape(a.shape().begin(), a.shape().end());
  return RoArray<T>(a.as<T>(), shape.size(), shape.data(), nb::handle());
}

/// A numpy array that owns a copy of `values` (for results, not for the bundle's arrays).
template <typename T>
OwnedArray<T> owned(std::vector<T> values, std::vector<size_t> shape) {
  auto* v = new std::vector<T>(std::move(values));
  nb::capsule owner(v, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return OwnedArray<T>(v->data(), shape.size(), shape.data(), owner);
}

OwnedArray<double> matrix(const Eigen::Isometry3d& T) {
  std::vector<double> m(16);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<size_t>(r * 4 + c)] = T.matrix()(r, c);
  return owned(std::move(m), {4, 4});
}

Eigen::Isometry3d isometry(const nb::ndarray<const double, nb::shape<4, 4>, nb::c_contig>& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m(r, c);
  return T;
}

/// The bundle and the arrays the runtime does not keep mapped (viewpoints, strengths).
struct PyBundle {
  Bundle b;
  MappedNpy viewpoints, strength, strength_fused;

  PyBundle(const std::string& dir, bool verify_hashes, const std::string& expected_map) {
    BundleLoadOptions o;
    o.verify_hashes = verify_hashes;
    o.expected_map = expected_map;
    b = Bundle::load(dir, o);
    namespace f = bundle::files;
    viewpoints = MappedNpy(b.dir / f::kViewpoints, "<f4");
    strength = MappedNpy(b.dir / f::kStrength, "<f4");
    strength_fused = MappedNpy(b.dir / f::kStrengthFused, "<f4");
  }
  std::string manifestJson() const {
    std::ifstream in(b.dir / bundle::files::kManifest);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

/// One search over a bundle (a SearchSession: the explored mask, NewA through Vᵀ, the views
/// taken, the blacklist) and the observer of its clouds.
struct PySearch {
  const PyBundle* bundle;
  SearchSession session;
  CloudObserver observer;

  PySearch(const PyBundle& pb, const RobotOptions& r, const std::string& policy_name,
           int give_up_after, const std::optional<std::vector<double>>& prior)
      : bundle(&pb), session(pb.b, options(r, policy_name, give_up_after, prior)), observer(pb.b) {}

  static SessionOptions options(const RobotOptions& r, const std::string& policy_name,
                                int give_up_after,
                                const std::optional<std::vector<double>>& prior) {
    SessionOptions o;
    o.policy = parsePolicy(policy_name);
    o.robot = r;
    o.give_up_after = give_up_after;
    if (prior) {
      o.prior.mass = *prior;
      o.prior.source = {{"kind", "python"}};
    }
    return o;
  }

  std::string nextView(const std::array<double, 3>& pose,
                       const std::optional<std::string>& policy_name,
                       const std::vector<int64_t>& blacklist,
                       const std::optional<std::vector<std::array<double, 2>>>& region) {
    for (const int64_t v : blacklist) session.blacklist(v);
    if (region) session.setRegion(*region);
    const Pose2 p{pose[0], pose[1], pose[2]};
    return dumpJson(planToJson(
        policy_name ? session.plan(p, parsePolicy(*policy_name)) : session.plan(p), session));
  }

  nb::dict take(int64_t viewpoint, const std::optional<std::vector<int32_t>>& cells) {
    const ViewTaken t = cells ? session.taken(viewpoint, *cells) : session.taken(viewpoint);
    nb::dict d;
    d["viewpoint"] = t.viewpoint;
    d["new_cells"] = owned(std::vector<int32_t>(t.new_cells), {t.new_cells.size()});
    d["given_up"] = owned(std::vector<int32_t>(t.given_up), {t.given_up.size()});
    return d;
  }

  nb::dict observe(const nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig>& points,
                   const nb::ndarray<const double, nb::shape<4, 4>, nb::c_contig>& T_map_camera,
                   bool apply) {
    PointCloud cloud;
    cloud.width = static_cast<int32_t>(points.shape(0));
    cloud.height = 1;
    cloud.points.resize(points.shape(0));
    const float* p = points.data();
    for (size_t i = 0; i < cloud.points.size(); ++i)
      cloud.points[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    const Observation o =
        observer.observe(cloud, isometry(T_map_camera), session.search().exploredMask());
    if (!o.problem.empty()) throw Error("observe: " + o.problem);
    int64_t applied = 0;
    if (apply) applied = session.explore(o.new_cells);
    nb::dict d;
    d["points"] = o.points;
    d["non_finite"] = o.non_finite;
    d["out_of_range"] = o.out_of_range;
    d["off_map"] = o.off_map;
    d["off_container"] = o.off_container;
    d["used"] = o.used;
    d["seen_cells"] = owned(o.seen_cells, {o.seen_cells.size()});
    d["new_cells"] = owned(o.new_cells, {o.new_cells.size()});
    d["new_area_m2"] = o.new_area_m2;
    d["applied"] = applied;
    d["warnings"] = o.warnings;
    return d;
  }
};

/// The depth camera over one world (its Embree scene built once).
struct PyRenderer {
  World world;
  std::unique_ptr<DepthRenderer> renderer;
  CameraMount mount;
  bool mount_from_bundle = false;

  PyRenderer(const std::string& world_path, const PyBundle* b,
             const std::vector<std::string>& model_path) {
    SdfOptions sdf;
    for (const auto& p : model_path) sdf.model_path.emplace_back(p);
    world = loadWorld(world_path, sdf);
    renderer = std::make_unique<DepthRenderer>(world);
    if (b) {
      mount = b->b.manifest.camera;
      mount_from_bundle = true;
    } else {
      mount = BakeOptions{}.mount();
    }
  }

  nb::dict render(const std::array<double, 3>& pose, const std::string& noise, uint64_t seed,
                  double tilt_deg, const std::string& frame, double max_incidence_deg) const {
    RenderOptions ro;
    ro.noise.model = parseNoiseModel(noise);
    ro.noise.seed = seed;
    ro.noise.quantization.enabled = ro.noise.model != NoiseModel::kNone;
    ro.max_incidence_deg = max_incidence_deg;
    if (frame != "camera" && frame != "map")
      throw Error("frame must be 'camera' (the optical frame, as a Kinect driver) or 'map'");
    ViewRequest v;
    v.pose = {pose[0], pose[1], pose[2]};
    v.tilt_deg = tilt_deg;
    v.render = ro;
    v.floor_from_world = !mount_from_bundle;
    RenderedView rv;
    {
      nb::gil_scoped_release release;
      rv = renderView(*renderer, world, mount, v);
    }
    const RenderedFrame& f = rv.frame;
    const Eigen::Isometry3d& T = rv.T_map_camera;
    std::vector<float> xyz;
    xyz.reserve(f.cloud.points.size() * 3);
    for (const auto& p : f.cloud.points) {
      const Eigen::Vector3d q = frame == "map" && isFinitePoint(p)
                                    ? Eigen::Vector3d(T * Eigen::Vector3d(p[0], p[1], p[2]))
                                    : Eigen::Vector3d(p[0], p[1], p[2]);
      xyz.insert(xyz.end(),
                 {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
    }
    nb::dict d;
    d["points"] = owned(std::move(xyz), {static_cast<size_t>(f.cloud.height),
                                         static_cast<size_t>(f.cloud.width), 3});
    d["T_map_camera"] = matrix(T);
    d["frame"] = frame;
    d["rays"] = f.rays;
    d["returns"] = f.returns;
    d["grazing"] = f.grazing;
    d["out_of_range"] = f.out_of_range;
    d["noise"] = noiseModelName(ro.noise.model);
    return d;
  }
};

/// vantage.Bundle: the bundle and its arrays as read-only views of the mapped files.
void bindBundle(nb::module_& m) {
  nb::class_<PyBundle>(m, "Bundle")
      .def(nb::init<const std::string&, bool, const std::string&>(), "path"_a,
           "verify_hashes"_a = true, "expected_map"_a = "")
      .def_prop_ro("path", [](const PyBundle& b) { return b.b.dir.string(); })
      .def_prop_ro(
          "coverage_ceiling", [](const PyBundle& b) { return b.b.coverageCeiling(); },
          "share of the container area some reachable viewpoint sees (NaN: not recorded)")
      .def_prop_ro(
          "coverage", [](const PyBundle& b) { return b.b.manifest.coverage_json; },
          "the bake's coverage report as JSON text (why cells are never seen)")
      .def_prop_ro(
          "viewpoints", [](const PyBundle& b) { return view<float>(b.viewpoints); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "targets", [](const PyBundle& b) { return view<float>(b.b.targets); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "strength", [](const PyBundle& b) { return view<float>(b.strength); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "strength_fused", [](const PyBundle& b) { return view<float>(b.strength_fused); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "v_offsets", [](const PyBundle& b) { return view<int64_t>(b.b.v_offsets); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "v_rows", [](const PyBundle& b) { return view<uint8_t>(b.b.v_rows); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "vt_offsets", [](const PyBundle& b) { return view<int64_t>(b.b.vt_offsets); },
          nb::rv_policy::reference_internal)
      .def_prop_ro(
          "vt_rows", [](const PyBundle& b) { return view<uint8_t>(b.b.vt_rows); },
          nb::rv_policy::reference_internal)
      .def(
          "_unpack",
          [](const PyBundle& b, bool transposed) {
            CsrPattern a = unpackPattern(transposed ? b.b.visibilityT() : b.b.visibility());
            const size_t rows = a.indptr.size(), nnz = a.indices.size();
            return nb::make_tuple(owned(std::move(a.indptr), {rows}),
                                  owned(std::move(a.indices), {nnz}));
          },
          "transposed"_a, "V's (or Vᵀ's) plain CSR arrays, indptr and indices, decoded")
      .def_prop_ro("n_viewpoints", [](const PyBundle& b) { return b.b.viewpoints(); })
      .def_prop_ro("n_cells", [](const PyBundle& b) { return b.b.cells(); })
      .def_prop_ro("orientations", [](const PyBundle& b) { return b.b.orientations; })
      .def_prop_ro("yaw_rad", [](const PyBundle& b) { return b.b.yaw_rad; })
      .def_prop_ro("grid_shape",
                   [](const PyBundle& b) {
                     return std::array<int, 2>{b.b.grid_height, b.b.grid_width};
                   })
      .def_prop_ro("stride_m", [](const PyBundle& b) { return b.b.stride_m; })
      .def_prop_ro("origin_m",
                   [](const PyBundle& b) {
                     return std::array<double, 2>{b.b.origin_x_m, b.b.origin_y_m};
                   })
      .def_prop_ro("resolution_m", [](const PyBundle& b) { return b.b.resolution_m; })
      .def_prop_ro("cell_area_m2", [](const PyBundle& b) { return b.b.cellArea(); })
      .def_prop_ro("total_area_m2", [](const PyBundle& b) { return b.b.total_area_m2; })
      .def_prop_ro("mapped_bytes", [](const PyBundle& b) { return b.b.mappedBytes(); })
      .def("_manifest_json", &PyBundle::manifestJson)
      .def(
          "camera_pose",
          [](const PyBundle& b, int64_t v) {
            b.b.checkViewpoint(v);
            return matrix(b.b.cameraPose(v));
          },
          "viewpoint"_a);
}

/// vantage.Robot and vantage.Search: the robot's motion and one SearchSession.
void bindSearch(nb::module_& m) {
  nb::class_<RobotOptions>(m, "Robot")
      .def(nb::init<>())
      .def_rw("v_lin_mps", &RobotOptions::v_lin_mps)
      .def_rw("omega_radps", &RobotOptions::omega_radps)
      .def_rw("t_dwell_s", &RobotOptions::t_dwell_s)
      .def_rw("tilt_radps", &RobotOptions::tilt_radps)
      .def_static(
          "profile", [](const std::string& name) { return loadRobotProfile(name).motion; },
          "name"_a,
          "the speeds, tilt speed and dwell of a robot profile (maps/robots NAME or a file)");

  nb::class_<PySearch>(m, "Search")
      .def(nb::init<const PyBundle&, const RobotOptions&, const std::string&, int,
                    const std::optional<std::vector<double>>&>(),
           "bundle"_a, "robot"_a, "policy"_a = "viewpoint_time", "give_up_after"_a = 3,
           "prior"_a = nb::none(), nb::keep_alive<1, 2>())
      .def("_next_view", &PySearch::nextView, "pose"_a, "policy"_a = nb::none(),
           "blacklist"_a = std::vector<int64_t>{}, "region"_a = nb::none())
      .def("_take", &PySearch::take, "viewpoint"_a, "cells"_a = nb::none())
      .def("_observe", &PySearch::observe, "points"_a, "T_map_camera"_a, "apply"_a = true)
      .def(
          "observe_viewpoint",
          [](PySearch& s, int64_t v) {
            s.bundle->b.checkViewpoint(v);
            const std::vector<int32_t> row = s.bundle->b.visibility().row(v);
            return s.session.explore(row);
          },
          "viewpoint"_a,
          "The ideal sensor: explores every cell viewpoint v sees; returns how many were new (the "
          "view is not recorded as taken: take() does that).")
      .def("new_area",
           [](const PySearch& s, int64_t v) {
             s.bundle->b.checkViewpoint(v);
             return s.session.search().newArea(v) * s.bundle->b.cellArea();
           })
      .def(
          "blacklist", [](PySearch& s, int64_t v) { s.session.blacklist(v); }, "viewpoint"_a,
          "A viewpoint never to choose (a goal that failed).")
      .def(
          "set_camera_tilt",
          [](PySearch& s, double deg) { s.session.setCameraTilt(deg * M_PI / 180); }, "tilt_deg"_a,
          "The camera's tilt now, degrees beyond the mount's pitch.")
      .def_prop_ro("views", [](const PySearch& s) { return s.session.views(); })
      .def_prop_ro("failed", [](const PySearch& s) { return s.session.failed(); })
      .def_prop_ro("given_up", [](const PySearch& s) { return s.session.givenUp(); })
      .def_prop_ro("region", [](const PySearch& s) { return s.session.region(); })
      .def_prop_ro("camera_tilt_deg",
                   [](const PySearch& s) { return s.session.cameraTilt() * 180 / M_PI; })
      .def("state", [](const PySearch& s) { return s.session.state().toJson(); })
      .def("restore",
           [](PySearch& s, const std::string& text) {
             s.session.restore(SessionState::fromJson(text));
           })
      .def_prop_ro(
          "_explored",
          [](const PySearch& s) {
            const auto& m = s.session.search().exploredMask();
            return owned(std::vector<uint8_t>(m), {m.size()});
          },
          nb::rv_policy::move)  // a copy that owns itself
      .def(
          "_set_explored",
          [](PySearch& s, const nb::ndarray<const uint8_t, nb::ndim<1>, nb::c_contig>& mask) {
            s.session.setExploredMask(std::vector<uint8_t>(mask.data(), mask.data() + mask.size()));
          })
      .def("reset", [](PySearch& s) { s.session.reset(); })
      .def_prop_ro("explored_m2", [](const PySearch& s) { return s.session.search().prevAreaM2(); })
      .def_prop_ro("total_m2", [](const PySearch& s) { return s.session.search().totalAreaM2(); })
      .def_prop_ro("coverage", [](const PySearch& s) { return s.session.coverage(); });
}

/// vantage._bake, vantage.Renderer and vantage.read_pcd: the bake, the depth camera, PCD files.
void bindBakeAndSensor(nb::module_& m) {
  m.def(
      "_bake",
      [](const std::string& map, const std::string& semantics, const std::string& out,
         const std::string& backend, std::optional<int> yaws, std::optional<double> stride,
         std::optional<int> pixel_step, bool unknown_free, bool force, const std::string& config,
         const std::string& robot) {
        BakeOptions o;
        if (!robot.empty()) config::applyRobotProfile(loadRobotProfile(robot), &o);
        if (!config.empty()) config::applyBakeConfig(config, &o);
        o.backend = parseBackend(backend);
        if (yaws) o.yaws = *yaws;
        if (stride) o.viewpoint_stride_m = *stride;
        if (pixel_step) o.pixel_step = *pixel_step;
        if (unknown_free) o.unknown_occludes = false;
        BakeFiles files{map, semantics, out, force, {"python: vantage.bake", map, semantics, out},
                        {}};
        files.read_back = Bundle::readBack;
        BakeResult r;
        {
          nb::gil_scoped_release release;
          r = bakeFiles(files, config::readSemantics(semantics), o);
        }
        nb::dict d;
        d["path"] = out;
        d["containers"] = r.containers.containers.size();
        d["container_area_m2"] = r.containers.total_area_m2;
        d["positions"] = r.viewpoints.positions.size();
        d["orientations"] = r.viewpoints.orientations();
        d["pairs"] = r.visibility.nnz();
        d["coverage_ceiling"] = r.coverage.ceiling();
        nb::dict seconds;
        for (const auto& [k, v] : r.seconds) seconds[k.c_str()] = v;
        d["seconds"] = seconds;
        return d;
      },
      "map"_a, "semantics"_a, "out"_a, "backend"_a = "embree", "yaws"_a = nb::none(),
      "viewpoint_stride"_a = nb::none(), "pixel_step"_a = nb::none(), "unknown_free"_a = false,
      "force"_a = false, "config"_a = "", "robot"_a = "");

  nb::class_<PyRenderer>(m, "Renderer")
      .def(nb::init<const std::string&, const PyBundle*, const std::vector<std::string>&>(),
           "world"_a, nb::arg("bundle").none() = nb::none(),
           "model_path"_a = std::vector<std::string>{})
      .def("render", &PyRenderer::render, "pose"_a, "noise"_a = "none", "seed"_a = 1,
           "tilt_deg"_a = 0.0, "frame"_a = "camera", "max_incidence_deg"_a = 85.0);

  m.def(
      "read_pcd",
      [](const std::string& path) {
        const PointCloud c = readPcd(path);
        std::vector<float> xyz;
        xyz.reserve(c.points.size() * 3);
        for (const auto& p : c.points) xyz.insert(xyz.end(), {p[0], p[1], p[2]});
        nb::dict d;
        if (c.organized())
          d["points"] = owned(std::move(xyz),
                              {static_cast<size_t>(c.height), static_cast<size_t>(c.width), 3});
        else
          d["points"] = owned(std::move(xyz), {c.points.size(), 3});
        d["sensor_pose"] = matrix(c.sensor_pose);
        return d;
      },
      "path"_a, "An organized (H×W×3) or unorganized (N×3) float32 cloud and its VIEWPOINT.");
}

}  // namespace vantage::python

NB_MODULE(_vantage, m) {
  using namespace vantage;
  using namespace vantage::python;
  m.doc() = "vantage: next best views for object search (native part; use the vantage package)";
  nb::exception<Error>(m, "Error", PyExc_RuntimeError);
  bindBundle(m);
  bindSearch(m);
  bindBakeAndSensor(m);
}
