// Training views, test scenes and precision/recall against K (train.h).
#include "vantage/training/train.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/image.h"

namespace vantage::training {

namespace {
constexpr double kPi = 3.14159265358979323846;
const Rgb kClassColours[] = {{214, 39, 40},   {31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                             {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                             {188, 189, 34},  {23, 190, 207}};

Eigen::Affine3d placement(double x, double y, double z, double yaw) {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

int32_t classOf(const std::vector<std::string>& classes, const std::string& c) {
  const auto it = std::find(classes.begin(), classes.end(), c);
  return it == classes.end() ? -1 : static_cast<int32_t>(it - classes.begin());
}
}  // namespace

TrainOptions trainDefaults() {
  TrainOptions o;
  o.render.noise.model = NoiseModel::kNguyen2012;
  o.render.noise.quantization.enabled = true;
  o.render.noise.seed = 1;
  return o;
}

World tableWorld(const TrainOptions& o) {
  World w;
  w.name = "training_table";
  w.addObject("floor", "floor", makeBox({8.0, 8.0, 0.02}), placement(0, 0, -0.01, 0));
  const double top = 0.04, leg = 0.05, h = o.table_height_m;
  w.addObject("table", "table", makeBox({o.table_length_m, o.table_width_m, top}),
              placement(0, 0, h - top / 2, 0));
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      w.addObject("table_leg", "table", makeBox({leg, leg, h - top}),
                  placement(sx * (o.table_length_m / 2 - leg), sy * (o.table_width_m / 2 - leg),
                            (h - top) / 2, 0));
  return w;
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();  // straight down: any right will do
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

std::vector<int32_t> standingPixels(const PointCloud& cloud,
                                    const std::vector<int32_t>& object_of_pixel,
                                    const Eigen::Isometry3d& T, double support_z,
                                    const SegmentOptions& o) {
  const double lower = o.min_height_m > 0 ? o.min_height_m : o.plane_threshold_m + 0.005;
  std::vector<int32_t> out = object_of_pixel;
  for (size_t i = 0; i < out.size() && i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    if (out[i] >= 0 &&
        (!isFinitePoint(p) || (T * Eigen::Vector3d(p[0], p[1], p[2])).z() <= support_z + lower))
      out[i] = -1;
  }
  return out;
}

std::vector<ClusterMatch> matchClusters(const TabletopSegmentation& s,
                                        const std::vector<int32_t>& object_of_pixel,
                                        const std::vector<size_t>& candidates, double min_iou) {
  std::map<int32_t, int64_t> pixels;  // candidate → its pixels in the frame
  for (const int32_t o : object_of_pixel)
    if (o >= 0 &&
        std::find(candidates.begin(), candidates.end(), static_cast<size_t>(o)) != candidates.end())
      ++pixels[o];
  std::vector<ClusterMatch> out(s.clusters.size());
  for (size_t k = 0; k < s.clusters.size(); ++k) {
    std::map<int32_t, int64_t> inter;
    for (const int32_t i : s.clusters[k]) {
      const int32_t o = object_of_pixel[static_cast<size_t>(i)];
      if (pixels.count(o)) ++inter[o];
    }
    for (const auto& [o, n] : inter) {
      const double iou =
          static_cast<double>(n) /
          static_cast<double>(pixels[o] + static_cast<int64_t>(s.clusters[k].size()) - n);
      if (iou > out[k].nearest_iou) {
        out[k].nearest_object = o;
        out[k].nearest_iou = iou;
      }
      if (iou >= min_iou && iou > out[k].iou) {
        out[k].object = o;
        out[k].iou = iou;
      }
    }
  }
  return out;
}

namespace {

/// One training view: its signature (empty when it gave none, and why) and where it was taken.
struct TrainingView {
  std::vector<float> sig;
  float az = 0, d = 0, h = 0, points = 0;
  std::string why;
};

/// View v of object oi (world object `index`, `height` m tall, on the table): azimuth fastest,
/// then distance, then height.
TrainingView renderTrainingView(const DepthRenderer& renderer, const TrainOptions& o, size_t oi,
                                int64_t v, double height, size_t index) {
  TrainingView out;
  const int ia = static_cast<int>(v % o.azimuths);
  const size_t id = static_cast<size_t>(v / o.azimuths) % o.distances_m.size();
  const size_t ih = static_cast<size_t>(v / o.azimuths / o.distances_m.size());
  // Half a step of azimuth per height ring, so the rings do not repeat the same bearings.
  const double az = 2 * kPi * (ia + 0.5 * static_cast<double>(ih % 2)) / o.azimuths;
  out.az = static_cast<float>(az * 180 / kPi);
  out.d = static_cast<float>(o.distances_m[id]);
  out.h = static_cast<float>(o.camera_heights_m[ih]);
  const Eigen::Vector3d target(0, 0, o.table_height_m + height / 2);
  const Eigen::Vector3d eye(out.d * std::cos(az), out.d * std::sin(az), out.h);
  const Eigen::Isometry3d T = lookAt(eye, target);
  RenderOptions ro = o.render;
  ro.noise.seed = mixSeed(o.render.noise.seed, static_cast<uint64_t>(oi) * 1000003 + v);
  const RenderedFrame f = renderer.render(o.camera, T, ro);
  const SegmentOptions so = supportAt(o.segment, T, o.table_height_m, o.table_height_m);
  const TabletopSegmentation s = segmentTabletop(f.cloud, so);
  const std::vector<ClusterMatch> m = matchClusters(
      s, standingPixels(f.cloud, f.object_of_pixel, T, o.table_height_m, so), {index}, o.min_iou);
  int best = -1;
  for (size_t k = 0; k < m.size(); ++k)
    if (m[k].object >= 0 && (best < 0 || m[k].iou > m[best].iou)) best = static_cast<int>(k);
  if (!s.plane_found) {
    out.why = "no table plane (" + s.problem + ")";
  } else if (best < 0) {
    out.why = "no cluster covers the object with IoU ≥ " + std::to_string(o.min_iou);
  } else {
    out.sig = vfhSignature(f.cloud, s.clusters[best], o.descriptor);
    out.points = static_cast<float>(s.clusters[best].size());
    if (out.sig.empty()) out.why = "too few points for a signature";
  }
  return out;
}

/// Object oi's views into the training set: the signatures with their labels and poses, the
/// failures counted (a few kept as examples).
void keepViews(const CatalogObject& obj, size_t oi, const std::vector<TrainingView>& views,
               TrainingSet* ts) {
  ModelObject mo{obj.name, obj.cls, obj.file.empty() ? obj.primitive : obj.file.string(),
                 obj.file.empty() ? "" : sha256File(obj.file), 0};
  const int32_t label = classOf(ts->classes, obj.cls);
  for (const TrainingView& v : views) {
    ++ts->views;
    if (v.sig.empty()) {
      ++ts->failed;
      if (ts->failures.size() < 8)
        ts->failures.push_back(obj.name + " from " + std::to_string(v.d) + " m, height " +
                               std::to_string(v.h) + " m, azimuth " + std::to_string(v.az) +
                               "°: " + v.why);
      continue;
    }
    ts->data.signatures.insert(ts->data.signatures.end(), v.sig.begin(), v.sig.end());
    ts->data.labels.push_back(label);
    ts->data.views.insert(ts->data.views.end(), {static_cast<float>(oi), v.az, v.d, v.h, v.points});
    ++mo.views;
  }
  ts->objects.push_back(mo);
}

}  // namespace

TrainingSet renderTrainingSet(const std::vector<CatalogObject>& objects, const TrainOptions& o,
                              const std::function<void(int64_t, int64_t)>& progress) {
  TrainingSet ts;
  for (const auto& obj : objects)
    if (classOf(ts.classes, obj.cls) < 0) ts.classes.push_back(obj.cls);
  const int64_t per_object = static_cast<int64_t>(o.azimuths) *
                             static_cast<int64_t>(o.distances_m.size()) *
                             static_cast<int64_t>(o.camera_heights_m.size());
  const int64_t total = per_object * static_cast<int64_t>(objects.size());
  std::atomic<int64_t> done{0};
  std::mutex mu;
  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const CatalogObject& obj = objects[oi];
    World w = tableWorld(o);
    const TriangleMesh mesh = objectMesh(obj);
    const double height = mesh.triangleBounds().max.z();
    const size_t index =
        w.addObject(obj.name, "object:" + obj.name, mesh, placement(0, 0, o.table_height_m, 0));
    const DepthRenderer renderer(w);
    std::vector<TrainingView> views(static_cast<size_t>(per_object));
    tbb::parallel_for(int64_t{0}, per_object, [&](int64_t v) {
      views[static_cast<size_t>(v)] = renderTrainingView(renderer, o, oi, v, height, index);
      const int64_t n = ++done;
      if (progress && (n % std::max<int64_t>(1, total / 20) == 0 || n == total)) {
        const std::lock_guard<std::mutex> lock(mu);
        progress(n, total);
      }
    });
    keepViews(obj, oi, views, &ts);
  }
  return ts;
}

namespace {

/// The span test scenes are drawn from: where on the table, and the training's distances and
/// heights.
struct SceneSpan {
  double reach_x, reach_y, d_lo, d_hi, h_lo, h_hi;
  explicit SceneSpan(const TrainOptions& o)
      : reach_x(o.table_length_m / 2 - 0.1),
        reach_y(o.table_width_m / 2 - 0.1),
        d_lo(*std::min_element(o.distances_m.begin(), o.distances_m.end())),
        d_hi(*std::max_element(o.distances_m.begin(), o.distances_m.end())),
        h_lo(*std::min_element(o.camera_heights_m.begin(), o.camera_heights_m.end())),
        h_hi(*std::max_element(o.camera_heights_m.begin(), o.camera_heights_m.end())) {}
};

/// One test scene: the table with the target and its distractors, and the camera.
struct TestScene {
  World world;
  std::vector<std::pair<size_t, size_t>> placed;  ///< world object, catalogue object; target first
  Eigen::Isometry3d T_map_camera;
};

/// What a scene's frames showed: objects in view, those segmented, and fragments.
struct SceneCounts {
  int64_t visible = 0, segmented = 0, fragments = 0;
};

/// The scene's random draws, in the order they are made: `uni(a, b)` is uniform in [a, b).
struct SceneDraws {
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> U{0.0, 1.0};
  explicit SceneDraws(uint64_t seed) : rng(seed) {}
  double unit() { return U(rng); }
  double uni(double a, double b) { return a + (b - a) * U(rng); }
};

/// n_distractors objects of other classes beside the target at (tx, ty) (fewer where no place
/// is found), the first between the camera (bearing az) and the target when `occlude`.
void placeDistractors(const std::vector<CatalogObject>& objects,
                      const std::vector<TriangleMesh>& meshes, const TrainOptions& o,
                      const SceneSpan& span, size_t target, double tx, double ty, double az,
                      int n_distractors, bool occlude, SceneDraws& draws, TestScene* sc) {
  auto uni = [&](double a, double b) { return draws.uni(a, b); };
  std::vector<std::array<double, 2>> taken{{tx, ty}};
  for (int d = 0; d < n_distractors; ++d) {
    size_t pick = target;
    for (int tries = 0; tries < 50 && objects[pick].cls == objects[target].cls; ++tries)
      pick = static_cast<size_t>(uni(0, static_cast<double>(objects.size()) - 1e-9));
    if (objects[pick].cls == objects[target].cls) continue;
    for (int tries = 0; tries < 30; ++tries) {
      double x, y;
      if (d == 0 && occlude) {
        // Between the camera and the target, a little to one side: it hides part of it.
        const double r = uni(0.12, 0.18), side = uni(-0.06, 0.06);
        x = tx + r * std::cos(az) - side * std::sin(az);
        y = ty + r * std::sin(az) + side * std::cos(az);
      } else {
        const double a = uni(0, 2 * kPi), r = uni(0.16, 0.3);
        x = tx + r * std::cos(a);
        y = ty + r * std::sin(a);
      }
      if (std::abs(x) > span.reach_x || std::abs(y) > span.reach_y) continue;
      bool clear = true;
      for (const auto& p : taken) clear &= std::hypot(p[0] - x, p[1] - y) > 0.11;
      if (!clear) continue;
      taken.push_back({x, y});
      sc->placed.emplace_back(
          sc->world.addObject(objects[pick].name, "object:" + objects[pick].name, meshes[pick],
                              placement(x, y, o.table_height_m, uni(0, 2 * kPi))),
          pick);
      break;
    }
  }
}

/// Scene `scene`: its target (scene / scenes_per_object) near the middle of the table, at a yaw
/// and a camera bearing the training grid never had, with distractors; seeded by the scene.
TestScene makeTestScene(const std::vector<CatalogObject>& objects,
                        const std::vector<TriangleMesh>& meshes, const TrainOptions& o,
                        const TestOptions& t, const SceneSpan& span, int64_t scene) {
  const size_t target = static_cast<size_t>(scene / t.scenes_per_object);
  SceneDraws draws(mixSeed(t.seed, static_cast<uint64_t>(scene)));
  auto uni = [&](double a, double b) { return draws.uni(a, b); };
  TestScene sc{tableWorld(o), {}, Eigen::Isometry3d::Identity()};
  const double tx = uni(-0.15, 0.15), ty = uni(-0.12, 0.12);
  sc.placed.emplace_back(
      sc.world.addObject(objects[target].name, "object:" + objects[target].name, meshes[target],
                         placement(tx, ty, o.table_height_m, uni(0, 2 * kPi))),
      target);
  // Distances and heights over the training's span (a little beyond its ends), never its grid.
  const double az = uni(0, 2 * kPi), dist = uni(span.d_lo + 0.05, span.d_hi + 0.05),
               cam_h = uni(span.h_lo - 0.05, span.h_hi + 0.05);
  const int n_distractors = static_cast<int>(std::floor(uni(0, t.distractors_max + 1 - 1e-9)));
  const bool occlude = draws.unit() < t.occlusion_share && n_distractors > 0;
  placeDistractors(objects, meshes, o, span, target, tx, ty, az, n_distractors, occlude, draws,
                   &sc);
  const double height = meshes[target].triangleBounds().max.z();
  const Eigen::Vector3d aim(tx, ty, o.table_height_m + height / 2);
  const Eigen::Vector3d eye = aim + Eigen::Vector3d(dist * std::cos(az), dist * std::sin(az), 0);
  sc.T_map_camera = lookAt({eye.x(), eye.y(), cam_h}, aim);
  return sc;
}

/// Tests the scene's frames against the store: the first frame, and with more than one the
/// per-pixel mean and the voxel merge of them all.
class SceneTest {
 public:
  SceneTest(const TestScene& sc, const std::vector<CatalogObject>& objects, const ModelStore& store,
            const TrainOptions& o, int64_t scene)
      : sc_(sc),
        objects_(objects),
        store_(store),
        o_(o),
        scene_(scene),
        so_(supportAt(o.segment, sc.T_map_camera, o.table_height_m, o.table_height_m)) {
    for (const auto& p : sc.placed) candidates_.push_back(p.first);
  }

  /// Renders the frames (the first also gives the truth each cluster is matched with) and counts
  /// the objects in view.
  std::vector<PointCloud> render(int n_frames, SceneCounts* c) {
    const DepthRenderer renderer(sc_.world);
    std::vector<PointCloud> frames;
    for (int fi = 0; fi < n_frames; ++fi) {
      RenderOptions ro = o_.render;
      ro.noise.seed = mixSeed(o_.render.noise.seed ^ 0x7e57u,
                              static_cast<uint64_t>(scene_) * 64 + static_cast<uint64_t>(fi));
      RenderedFrame f = renderer.render(o_.camera, sc_.T_map_camera, ro);
      if (fi == 0)
        object_of_pixel_ =
            standingPixels(f.cloud, f.object_of_pixel, sc_.T_map_camera, o_.table_height_m, so_);
      frames.push_back(std::move(f.cloud));
    }
    std::map<int32_t, int64_t> pixels;
    for (const int32_t p : object_of_pixel_) ++pixels[p];
    for (const auto& p : sc_.placed)
      c->visible += pixels[static_cast<int32_t>(p.first)] >= o_.segment.min_cluster_points;
    return frames;
  }

  /// An organized cloud (one frame, or the per-pixel mean of frames at one pose): the truth by
  /// pixel IoU. Mode 0 counts the segmented objects and the fragments.
  void organized(const PointCloud& cloud, int mode, SceneCounts* c,
                 std::vector<TestSample>* out) const {
    const TabletopSegmentation s = segmentTabletop(cloud, so_);
    const std::vector<ClusterMatch> m = matchClusters(s, object_of_pixel_, candidates_, o_.min_iou);
    for (size_t k = 0; k < s.clusters.size(); ++k) {
      if (mode == 0) (m[k].object >= 0 ? c->segmented : c->fragments) += 1;
      const std::vector<float> sig = vfhSignature(cloud, s.clusters[k], o_.descriptor);
      if (sig.empty()) continue;
      TestSample ts;
      ts.scene = static_cast<int32_t>(scene_);
      ts.mode = mode;
      ts.points = static_cast<int32_t>(s.clusters[k].size());
      ts.iou = m[k].nearest_iou;
      if (m[k].nearest_object >= 0)
        ts.overlaps = sc_.world.objects[static_cast<size_t>(m[k].nearest_object)].name;
      if (m[k].object >= 0) ts.truth = classOfObject(static_cast<size_t>(m[k].object));
      ts.neighbours = store_.nearest(sig.data(), kMaxK);
      out->push_back(ts);
    }
  }

  /// Voxel-merged frames have no pixel grid: a cluster stands for the object holding most of its
  /// points (inside the object's box, 1 cm wider), when that is at least half of them.
  void voxelMerged(const PointCloud& merged, std::vector<TestSample>* out) const {
    const TabletopSegmentation s = segmentTabletop(merged, so_);
    for (const auto& cluster : s.clusters) {
      const std::vector<float> sig = vfhSignature(merged, cluster, o_.descriptor);
      if (sig.empty()) continue;
      std::map<size_t, int64_t> inside;
      for (const int32_t i : cluster) {
        const auto& p = merged.points[static_cast<size_t>(i)];
        const Eigen::Vector3d q = sc_.T_map_camera * Eigen::Vector3d(p[0], p[1], p[2]);
        for (const auto& pl : sc_.placed) {
          const Aabb& b = sc_.world.objects[pl.first].bounds;
          if ((q.array() >= b.min.array() - 0.01).all() &&
              (q.array() <= b.max.array() + 0.01).all())
            ++inside[pl.first];
        }
      }
      TestSample ts;
      ts.scene = static_cast<int32_t>(scene_);
      ts.mode = 2;
      for (const auto& [obj, n] : inside)
        if (2 * n >= static_cast<int64_t>(cluster.size())) ts.truth = classOfObject(obj);
      ts.neighbours = store_.nearest(sig.data(), kMaxK);
      out->push_back(ts);
    }
  }

 private:
  int32_t classOfObject(size_t world_object) const {
    for (const auto& p : sc_.placed)
      if (p.first == world_object) return classOf(store_.info().classes, objects_[p.second].cls);
    return -1;
  }

  const TestScene& sc_;
  const std::vector<CatalogObject>& objects_;
  const ModelStore& store_;
  const TrainOptions& o_;
  int64_t scene_;
  SegmentOptions so_;
  std::vector<size_t> candidates_;
  std::vector<int32_t> object_of_pixel_;
};

/// Every test sample of one scene.
std::vector<TestSample> testScene(const TestScene& sc, const std::vector<CatalogObject>& objects,
                                  const ModelStore& store, const TrainOptions& o,
                                  const TestOptions& t, int64_t scene, SceneCounts* c) {
  SceneTest test(sc, objects, store, o, scene);
  const int n_frames = std::max(1, t.accumulate_frames);
  const std::vector<PointCloud> frames = test.render(n_frames, c);
  std::vector<TestSample> out;
  test.organized(frames.front(), 0, c, &out);
  if (n_frames > 1) {
    test.organized(accumulateFrames(frames, Accumulation::kPixelMean), 1, c, &out);
    test.voxelMerged(accumulateFrames(frames, Accumulation::kVoxel), &out);
  }
  return out;
}

}  // namespace

TestSet renderTestSet(const std::vector<CatalogObject>& objects, const ModelStore& store,
                      const TrainOptions& o, const TestOptions& t,
                      const std::function<void(int64_t, int64_t)>& progress) {
  std::vector<TriangleMesh> meshes;
  for (const auto& obj : objects) meshes.push_back(objectMesh(obj));
  const int64_t total = static_cast<int64_t>(objects.size()) * t.scenes_per_object;
  std::vector<std::vector<TestSample>> per_scene(static_cast<size_t>(total));
  std::vector<SceneCounts> counts(static_cast<size_t>(total));
  std::atomic<int64_t> done{0};
  std::mutex mu;
  const SceneSpan span(o);
  tbb::parallel_for(int64_t{0}, total, [&](int64_t scene) {
    const TestScene sc = makeTestScene(objects, meshes, o, t, span, scene);
    per_scene[static_cast<size_t>(scene)] =
        testScene(sc, objects, store, o, t, scene, &counts[static_cast<size_t>(scene)]);
    const int64_t n = ++done;
    if (progress && (n % std::max<int64_t>(1, total / 10) == 0 || n == total)) {
      const std::lock_guard<std::mutex> lock(mu);
      progress(n, total);
    }
  });
  TestSet ts;
  ts.scenes = total;
  for (size_t s = 0; s < per_scene.size(); ++s) {
    ts.samples.insert(ts.samples.end(), per_scene[s].begin(), per_scene[s].end());
    ts.objects_visible += counts[s].visible;
    ts.objects_segmented += counts[s].segmented;
    ts.fragments += counts[s].fragments;
  }
  return ts;
}

PrCurves prCurves(const TestSet& t, const std::vector<std::string>& classes, int mode,
                  double unknown_distance, double min_precision, int fixed_k) {
  PrCurves pr;
  pr.classes = classes;
  const size_t C = classes.size();
  pr.precision.assign(C, std::vector<double>(kMaxK, NAN));
  pr.recall.assign(C, std::vector<double>(kMaxK, NAN));
  std::vector<std::vector<std::vector<int64_t>>> conf(
      kMaxK, std::vector<std::vector<int64_t>>(C + 1, std::vector<int64_t>(C + 1, 0)));
  for (const auto& s : t.samples) {
    if (s.mode != mode) continue;
    for (int k = 1; k <= kMaxK; ++k) {
      const std::vector<Neighbour> nn(
          s.neighbours.begin(),
          s.neighbours.begin() + std::min<size_t>(static_cast<size_t>(k), s.neighbours.size()));
      const Classification c = voteNeighbours(nn, classes, unknown_distance);
      const size_t truth = s.truth >= 0 ? static_cast<size_t>(s.truth) : C;
      const size_t pred = c.unknown || c.label < 0 ? C : static_cast<size_t>(c.label);
      ++conf[k - 1][truth][pred];
    }
  }
  for (int k = 0; k < kMaxK; ++k)
    for (size_t c = 0; c < C; ++c) {
      int64_t predicted = 0, actual = 0;
      for (size_t i = 0; i <= C; ++i) {
        predicted += conf[k][i][c];
        actual += conf[k][c][i];
      }
      if (predicted > 0) pr.precision[c][k] = static_cast<double>(conf[k][c][c]) / predicted;
      if (actual > 0) pr.recall[c][k] = static_cast<double>(conf[k][c][c]) / actual;
    }
  // The paper's rule: the largest K that keeps every class's precision above min_precision (a
  // class never predicted fails it: it could never be found).
  int best_min_k = 1;
  double best_min = -1;
  for (int k = 1; k <= kMaxK; ++k) {
    double lo = 1;
    for (size_t c = 0; c < C; ++c)
      lo = std::min(lo, std::isnan(pr.precision[c][k - 1]) ? 0.0 : pr.precision[c][k - 1]);
    if (lo > min_precision) pr.chosen_k = k;
    if (lo > best_min) best_min = lo, best_min_k = k;
  }
  std::ostringstream rule;
  if (pr.chosen_k > 0) {
    rule << "largest K in 1.." << kMaxK << " with precision > " << min_precision
         << " for every class (paper §5.2)";
  } else {
    pr.chosen_k = best_min_k;
    rule << "no K keeps precision > " << min_precision << " for every class; K with the highest "
         << "lowest class precision (" << best_min << ")";
  }
  pr.k_rule = rule.str();
  if (fixed_k > 0) {
    pr.chosen_k = std::min(fixed_k, kMaxK);
    pr.k_rule = "K = " + std::to_string(pr.chosen_k) + " as given";
  }
  pr.confusion = conf[pr.chosen_k - 1];
  for (int k = 0; k < kMaxK; ++k) {
    int64_t right = 0, all = 0;
    for (size_t i = 0; i < C; ++i)
      for (size_t j = 0; j <= C; ++j) {
        all += conf[k][i][j];
        if (i == j) right += conf[k][i][j];
      }
    pr.accuracy_by_k.push_back(all ? static_cast<double>(right) / all : 0);
  }
  pr.accuracy_at_k = pr.accuracy_by_k[pr.chosen_k - 1];
  return pr;
}

void plotPrCurves(const PrCurves& pr, const std::string& title, const std::string& png) {
  const int panel_w = 420, panel_h = 300, left = 50, top = 60, gap = 70;
  const int W = left + 2 * panel_w + gap + 190, H = top + panel_h + 60;
  Image img(W, H);
  img.text(8, 10, title, {0, 0, 0}, 2);
  for (int p = 0; p < 2; ++p) {
    const int x0 = left + p * (panel_w + gap), y0 = top;
    img.text(x0, y0 - 18, p == 0 ? "precision" : "recall", {0, 0, 0}, 2);
    for (int t = 0; t <= 4; ++t) {
      const int y = y0 + panel_h - panel_h * t / 4;
      img.fillRect(x0, y, x0 + panel_w, y + 1, {220, 220, 220});
      char buf[8];
      std::snprintf(buf, sizeof buf, "%.2f", t / 4.0);
      img.text(x0 - 32, y - 4, buf, {0, 0, 0}, 1);
    }
    for (int k = 1; k <= kMaxK; k += (k == 1 ? 4 : 5)) {
      const double x = x0 + panel_w * (k - 1.0) / (kMaxK - 1);
      img.fillRect(static_cast<int>(x), y0, static_cast<int>(x) + 1, y0 + panel_h, {235, 235, 235});
      img.text(static_cast<int>(x) - 4, y0 + panel_h + 6, std::to_string(k), {0, 0, 0}, 1);
    }
    img.text(x0 + panel_w / 2 - 6, y0 + panel_h + 22, "K", {0, 0, 0}, 2);
    if (p == 0) {  // the paper's 0.75 bar and the chosen K
      const int y = y0 + static_cast<int>(panel_h * 0.25);
      for (int x = x0; x < x0 + panel_w; x += 6) img.fillRect(x, y, x + 3, y + 1, {0, 0, 0});
    }
    const double xk = x0 + panel_w * (pr.chosen_k - 1.0) / (kMaxK - 1);
    for (int y = y0; y < y0 + panel_h; y += 6)
      img.fillRect(static_cast<int>(xk), y, static_cast<int>(xk) + 1, y + 3, {0, 0, 0});
    const auto& curves = p == 0 ? pr.precision : pr.recall;
    for (size_t c = 0; c < curves.size(); ++c)
      for (int k = 1; k < kMaxK; ++k) {
        const double a = curves[c][k - 1], b = curves[c][k];
        if (std::isnan(a) || std::isnan(b)) continue;
        img.line(x0 + panel_w * (k - 1.0) / (kMaxK - 1), y0 + panel_h * (1 - a),
                 x0 + panel_w * static_cast<double>(k) / (kMaxK - 1), y0 + panel_h * (1 - b),
                 kClassColours[c % 10], 2);
      }
  }
  const int lx = left + 2 * panel_w + gap + 20;
  for (size_t c = 0; c < pr.classes.size(); ++c) {
    img.fillRect(lx, top + 20 * static_cast<int>(c), lx + 14, top + 20 * static_cast<int>(c) + 10,
                 kClassColours[c % 10]);
    img.text(lx + 20, top + 20 * static_cast<int>(c), pr.classes[c], {0, 0, 0}, 1);
  }
  img.text(lx, top + 20 * static_cast<int>(pr.classes.size()) + 10,
           "dashed: K = " + std::to_string(pr.chosen_k), {0, 0, 0}, 1);
  img.writePng(png);
}

void plotConfusion(const PrCurves& pr, const std::string& title, const std::string& png) {
  const size_t C = pr.classes.size();
  const int cell = 44, left = 130, top = 130;
  const int W = left + cell * static_cast<int>(C + 1) + 20,
            H = top + cell * static_cast<int>(C + 1) + 50;
  Image img(W, H);
  img.text(8, 10, title, {0, 0, 0}, 2);
  img.text(8, 34, "rows: true class, columns: predicted (K = " + std::to_string(pr.chosen_k) + ")",
           {0, 0, 0}, 1);
  auto name = [&](size_t i, bool col) {
    return i < C ? pr.classes[i] : (col ? std::string("unknown") : std::string("no object"));
  };
  for (size_t i = 0; i <= C; ++i) {
    int64_t row = 0;
    for (size_t j = 0; j <= C; ++j) row += pr.confusion[i][j];
    img.text(8, top + static_cast<int>(i) * cell + cell / 2 - 4, name(i, false), {0, 0, 0}, 1);
    // Column names, one letter per line would be unreadable: numbered, with a key on top.
    img.text(left + static_cast<int>(i) * cell + 4, top - 16, std::to_string(i), {0, 0, 0}, 1);
    for (size_t j = 0; j <= C; ++j) {
      const double share = row ? static_cast<double>(pr.confusion[i][j]) / row : 0;
      const auto shade = static_cast<uint8_t>(255 - 200 * share);
      const Rgb bg = i == j ? Rgb{shade, 255, shade} : Rgb{255, shade, shade};
      const int x = left + static_cast<int>(j) * cell, y = top + static_cast<int>(i) * cell;
      img.fillRect(x, y, x + cell - 2, y + cell - 2, bg);
      img.text(x + 4, y + cell / 2 - 4, std::to_string(pr.confusion[i][j]), {0, 0, 0}, 1);
    }
  }
  std::string key;
  for (size_t j = 0; j <= C; ++j) key += std::to_string(j) + " " + name(j, true) + "  ";
  img.text(8, 56, key.substr(0, key.size() / 2), {60, 60, 60}, 1);
  img.text(8, 74, key.substr(key.size() / 2), {60, 60, 60}, 1);
  img.writePng(png);
}

std::string confusionMarkdown(const PrCurves& pr) {
  const size_t C = pr.classes.size();
  std::ostringstream md;
  md << "| true \\ predicted |";
  for (size_t j = 0; j < C; ++j) md << " " << pr.classes[j] << " |";
  md << " unknown | recall |\n|---|";
  for (size_t j = 0; j <= C + 1; ++j) md << "---|";
  md << "\n";
  for (size_t i = 0; i <= C; ++i) {
    int64_t row = 0;
    for (size_t j = 0; j <= C; ++j) row += pr.confusion[i][j];
    md << "| " << (i < C ? pr.classes[i] : "no object (fragment)") << " |";
    for (size_t j = 0; j <= C; ++j) md << " " << pr.confusion[i][j] << " |";
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.2f", row && i < C ? double(pr.confusion[i][i]) / row : NAN);
    md << " " << (i < C ? buf : "") << " |\n";
  }
  md << "| precision |";
  for (size_t j = 0; j < C; ++j) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.2f", pr.precision[j][pr.chosen_k - 1]);
    md << " " << buf << " |";
  }
  md << " | |\n";
  return md.str();
}

}  // namespace vantage::training
