// Recognition against independent truth: VFH's invariance to the frame and its normalised
// histograms (PCL's definition), the K-NN vote on hand-made neighbours, the FLANN index against
// brute force, frame accumulation against the √n the statistics promise, hostile model stores,
// precision/recall on hand-counted samples, and rendered views of unseen poses classified right.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"
#include "vantage/training/store.h"
#include "vantage/training/train.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

/// A rendered frame of `object` on the training table from (distance, azimuth, height).
struct View {
  RenderedFrame frame;
  Eigen::Isometry3d T;
  size_t object = 0;
};
View renderView(const std::string& object, double d, double az, double h, uint64_t seed = 1,
                double yaw = 0) {
  training::TrainOptions o = training::trainDefaults();
  o.render.noise.seed = seed;
  World w = training::tableWorld(o);
  ObjectCatalog cat;
  const TriangleMesh mesh = objectMesh(cat.find(object));
  Eigen::Affine3d P = Eigen::Affine3d::Identity();
  P.translate(Eigen::Vector3d(0, 0, o.table_height_m));
  P.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  View v;
  v.object = w.addObject("obj", "object:obj", mesh, P);
  const double top = mesh.triangleBounds().max.z();
  v.T =
      training::lookAt({d * std::cos(az), d * std::sin(az), h}, {0, 0, o.table_height_m + top / 2});
  v.frame = DepthRenderer(w).render(o.camera, v.T, o.render);
  return v;
}

std::vector<int32_t> objectPixels(const View& v) {
  std::vector<int32_t> idx;
  for (size_t i = 0; i < v.frame.object_of_pixel.size(); ++i)
    if (v.frame.object_of_pixel[i] == static_cast<int32_t>(v.object) &&
        isFinitePoint(v.frame.cloud.points[i]))
      idx.push_back(static_cast<int32_t>(i));
  return idx;
}

TEST(LookAt, TheOpticalAxisMeetsTheTargetAndImageDownIsDown) {
  const Eigen::Vector3d eye(1.0, 2.0, 1.5), target(0.2, 0.5, 0.8);
  const Eigen::Isometry3d T = training::lookAt(eye, target);
  const Eigen::Vector3d z = T.linear().col(2), y = T.linear().col(1);
  EXPECT_NEAR((z - (target - eye).normalized()).norm(), 0, 1e-12);
  EXPECT_LT(y.z(), 0);                           // image rows grow towards the floor
  EXPECT_NEAR(T.linear().col(0).z(), 0, 1e-12);  // no roll: x stays level
  EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
  // The target projects onto the principal point.
  const Eigen::Vector3d c = T.inverse() * target;
  EXPECT_NEAR(c.x() / c.z(), 0, 1e-12);
  EXPECT_NEAR(c.y() / c.z(), 0, 1e-12);
}

TEST(Vfh, NormalisedHistogramsInvariantToTheFrame) {
  const View v = renderView("cylinder:0.035x0.12", 1.0, 0.3, 1.2);
  const std::vector<int32_t> idx = objectPixels(v);
  ASSERT_GT(idx.size(), 500u);
  const std::vector<float> cam = vfhSignature(v.frame.cloud, idx);
  ASSERT_EQ(cam.size(), static_cast<size_t>(kVfhBins));
  // PCL's layout: f1, f2, f3 (45 bins each), the distance (45), the viewpoint (128); with
  // normalised bins each of the first four sums to 100 over the voxels but the centroid, and
  // the viewpoint part to 100.
  auto sum = [&](int from, int n) {
    return std::accumulate(cam.begin() + from, cam.begin() + from + n, 0.0);
  };
  for (int part = 0; part < 4; ++part) EXPECT_NEAR(sum(45 * part, 45), 100, 1.5) << part;
  EXPECT_NEAR(sum(180, 128), 100, 1e-3);
  // The same points in the map frame, seen from the camera's place there: the same signature
  // (VFH depends on the points, their normals and the viewpoint, not on the frame).
  // Without downsampling the point sets are the same up to rounding; with the default 5 mm
  // voxels (aligned with each frame's axes) they differ a little, far less than another view.
  const PointCloud map = toMapFrame(v.frame.cloud, v.T);
  DescriptorOptions fine;
  fine.voxel_m = 0.0002;
  const auto fine_cam = vfhSignature(v.frame.cloud, idx, fine);
  const auto fine_map = vfhSignature(map, idx, fine);
  ASSERT_EQ(fine_map.size(), fine_cam.size());
  EXPECT_LT(chiSquare(fine_cam.data(), fine_map.data()), 0.5);
  const std::vector<float> in_map = vfhSignature(map, idx);
  ASSERT_EQ(in_map.size(), cam.size());
  const View other = renderView("cylinder:0.035x0.12", 1.0, 0.3, 1.6);  // seen from higher up
  const auto from_above = vfhSignature(other.frame.cloud, objectPixels(other));
  EXPECT_LT(chiSquare(cam.data(), in_map.data()), 0.25 * chiSquare(cam.data(), from_above.data()));
  // Too few points: no signature, not a garbage one.
  EXPECT_TRUE(vfhSignature(v.frame.cloud, {idx[0], idx[1], idx[2]}).empty());
  DescriptorOptions bad;
  bad.voxel_m = 0;
  EXPECT_THROW(vfhSignature(v.frame.cloud, idx, bad), Error);
}

TEST(Vfh, TheSizeComponentTellsACubeFromABiggerOne) {
  // Same shape, twice the size: the angle histograms agree, the centimetre distances do not.
  const View small = renderView("box:0.05x0.05x0.05", 1.0, 0.5, 1.2, 1, 0.3);
  const View big = renderView("box:0.1x0.1x0.1", 1.0, 0.5, 1.2, 1, 0.3);
  DescriptorOptions shape_only;
  shape_only.size_component = false;
  const auto a = vfhSignature(small.frame.cloud, objectPixels(small), shape_only);
  const auto b = vfhSignature(big.frame.cloud, objectPixels(big), shape_only);
  const auto sa = vfhSignature(small.frame.cloud, objectPixels(small));
  const auto sb = vfhSignature(big.frame.cloud, objectPixels(big));
  ASSERT_FALSE(a.empty() || b.empty() || sa.empty() || sb.empty());
  for (int i = 135; i < 180; ++i) EXPECT_EQ(a[i], 0.0f);  // PCL's default: no size part
  EXPECT_GT(chiSquare(sa.data(), sb.data()), 2 * chiSquare(a.data(), b.data()) + 20);
}

TEST(Segment, ASecondTableInViewIsASecondSupport) {
  // The training table (top 0.75 m) and a low side table (top 0.45 m) beside it, a box on each.
  training::TrainOptions o = training::trainDefaults();
  World w = training::tableWorld(o);
  Eigen::Affine3d P = Eigen::Affine3d::Identity();
  P.translate(Eigen::Vector3d(0, 0.85, 0.225));
  w.addObject("side_table", "table", makeBox({0.6, 0.6, 0.45}), P);
  ObjectCatalog cat;
  const TriangleMesh box = objectMesh(cat.find("box:0.08x0.08x0.12"));
  Eigen::Affine3d A = Eigen::Affine3d::Identity(), B = Eigen::Affine3d::Identity();
  A.translate(Eigen::Vector3d(0.1, 0.0, 0.75));
  B.translate(Eigen::Vector3d(0.0, 0.85, 0.45));
  w.addObject("a", "object:a", box, A);
  w.addObject("b", "object:b", box, B);
  const Eigen::Isometry3d T = training::lookAt({1.6, 0.4, 1.3}, {0, 0.4, 0.5});
  const RenderedFrame f = DepthRenderer(w).render(o.camera, T, o.render);
  SegmentOptions so = supportAt(o.segment, T, 0.4, 0.8);
  const TabletopSegmentation one = segmentTabletop(f.cloud, so);
  ASSERT_TRUE(one.plane_found) << one.problem;
  EXPECT_EQ(one.clusters.size(), 1u);
  EXPECT_TRUE(one.more_planes.empty());
  so.max_supports = 3;
  const TabletopSegmentation both = segmentTabletop(f.cloud, so);
  ASSERT_EQ(both.clusters.size(), 2u);
  ASSERT_EQ(both.more_planes.size(), 1u);
  EXPECT_EQ(both.cluster_support, (std::vector<int32_t>{0, 1}));
  // The planes: 1.3 − 0.75 and 1.3 − 0.45 m below the camera, whichever RANSAC took first.
  const double d0 = both.plane[3], d1 = both.more_planes[0][3];
  EXPECT_NEAR(std::min(d0, d1), 0.55, 0.02);
  EXPECT_NEAR(std::max(d0, d1), 0.85, 0.02);
  // Each cluster is its box.
  for (size_t k = 0; k < 2; ++k) {
    std::map<int32_t, int> votes;
    for (const int32_t i : both.clusters[k]) ++votes[f.object_of_pixel[static_cast<size_t>(i)]];
    const auto best = std::max_element(votes.begin(), votes.end(),
                                       [](auto& a, auto& b) { return a.second < b.second; });
    EXPECT_EQ(w.objects[static_cast<size_t>(best->first)].name,
              k == 0 ? (d0 < d1 ? "a" : "b") : (d0 < d1 ? "b" : "a"));
  }
}

TEST(Knn, TheVoteByHand) {
  const std::vector<std::string> classes = {"mug", "can", "box"};
  // Ranks: can (0.1), mug (0.2), mug (0.3), can (0.4), box (0.5).
  const std::vector<Neighbour> nn = {
      {0, 1, 0.1f}, {1, 0, 0.2f}, {2, 0, 0.3f}, {3, 1, 0.4f}, {4, 2, 0.5f}};
  auto first = [&](int k) { return std::vector<Neighbour>(nn.begin(), nn.begin() + k); };
  EXPECT_EQ(voteNeighbours(first(1), classes, 0).cls, "can");
  EXPECT_EQ(voteNeighbours(first(3), classes, 0).cls, "mug");  // 2 votes to 1
  const Classification tie = voteNeighbours(first(4), classes, 0);
  EXPECT_EQ(tie.cls, "can");  // 2 : 2, the nearer neighbour's class wins
  EXPECT_EQ(tie.votes, 2);
  ASSERT_EQ(tie.votes_by_class.size(), 2u);
  EXPECT_EQ(tie.votes_by_class[1].first, "mug");
  const Classification far = voteNeighbours(first(5), classes, 0.05);
  EXPECT_TRUE(far.unknown);
  EXPECT_EQ(far.cls, "unknown");
  EXPECT_EQ(far.votes_by_class.front().first, "can");  // what it would have been
  EXPECT_TRUE(voteNeighbours({}, classes, 1).unknown);
  // χ² by hand: (1−3)²/4 + (2−0)²/2 + 0 = 1 + 2.
  const float x[3] = {1, 2, 0}, y[3] = {3, 0, 0};
  EXPECT_DOUBLE_EQ(chiSquare(x, y, 3), 3.0);
}

/// A store of n random histograms in `classes` classes.
ModelStoreData randomStore(int n, int classes, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::gamma_distribution<float> g(0.5f, 1.0f);
  ModelStoreData d;
  for (int i = 0; i < n; ++i) {
    for (int b = 0; b < kVfhBins; ++b) d.signatures.push_back(g(rng));
    d.labels.push_back(i % classes);
    d.views.insert(d.views.end(), {static_cast<float>(i % classes), 0, 1, 1, 100});
  }
  return d;
}
/// The manifest of randomStore(n, classes): one object per class, which gave its signatures.
ModelStoreInfo infoFor(int classes, const ModelStoreData& d) {
  ModelStoreInfo info;
  for (int c = 0; c < classes; ++c) {
    info.classes.push_back("class" + std::to_string(c));
    info.objects.push_back({"object" + std::to_string(c), info.classes.back(), "", "",
                            std::count(d.labels.begin(), d.labels.end(), c)});
  }
  info.unknown_distance = 1e9;
  return info;
}

TEST(ModelStore, TheIndexFindsWhatBruteForceFinds) {
  const fs::path dir = test::scratchDir();
  const ModelStoreData d = randomStore(1600, 4, 1);
  ModelStore::write(dir, infoFor(4, d), d);
  const ModelStore s = ModelStore::load(dir);
  ASSERT_EQ(s.size(), 1600);
  EXPECT_TRUE(ModelStore::isStore(dir));
  // A stored signature is its own nearest, at distance 0.
  const auto self = s.nearest(s.signature(123), 1);
  ASSERT_EQ(self.size(), 1u);
  EXPECT_EQ(self[0].signature, 123);
  EXPECT_EQ(self[0].distance, 0.0f);
  // New queries: FLANN's single kd-tree against brute force (both exact: the same neighbours).
  const ModelStoreData q = randomStore(200, 4, 2);
  int same = 0;
  for (int i = 0; i < 200; ++i) {
    const float* sig = q.signatures.data() + static_cast<size_t>(i) * kVfhBins;
    const auto a = s.nearest(sig, 5), e = s.nearestExact(sig, 5);
    ASSERT_EQ(a.size(), 5u);
    ASSERT_EQ(e.size(), 5u);
    EXPECT_NEAR(e[0].distance, chiSquare(sig, s.signature(e[0].signature)), 1e-2);
    EXPECT_GE(a[0].distance, e[0].distance - 1e-3);  // nothing nearer than the nearest
    same += a[0].signature == e[0].signature;
  }
  EXPECT_EQ(same, 200) << "the index found the exact nearest for " << same << " of 200";
}

TEST(ModelStore, HostileStoresGetOneClearMessage) {
  const fs::path dir = test::scratchDir();
  const ModelStoreData d = randomStore(50, 2, 3);
  auto fresh = [&](const std::string& name) {
    const fs::path p = dir / name;
    fs::create_directories(p);
    ModelStore::write(p, infoFor(2, d), d);
    return p;
  };
  auto expectError = [](const fs::path& p, const std::string& what) {
    try {
      ModelStore::load(p);
      ADD_FAILURE() << p << " loaded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  expectError(dir / "nowhere", "no such model store");
  fs::create_directories(dir / "empty");
  expectError(dir / "empty", "not a model store (no manifest.json)");
  {
    const fs::path p = fresh("missing");
    fs::remove(p / "labels.npy");
    expectError(p, "labels.npy is missing");
  }
  {
    const fs::path p = fresh("edited");
    std::vector<int32_t> labels(50, 1);
    writeNpy(p / "labels.npy", {50}, labels);
    expectError(p, "does not match its hash");
  }
  auto editManifest = [&](const std::string& name, const std::function<void(nlohmann::json&)>& f) {
    const fs::path p = fresh(name);
    nlohmann::json m = nlohmann::json::parse(std::ifstream(p / "manifest.json"));
    f(m);
    std::ofstream(p / "manifest.json") << m.dump();
    return p;
  };
  expectError(editManifest("version", [](auto& m) { m["vantage_model_store"] = 99; }),
              "model store format 99, this vantage reads 1");
  expectError(editManifest("descriptor", [](auto& m) { m["descriptor"]["name"] = "esf"; }),
              "this vantage matches VFH");
  expectError(editManifest("k", [](auto& m) { m["k"] = 51; }), "k = 51 must be in [1, 50]");
  expectError(editManifest("count", [](auto& m) { m["signatures"] = 1LL << 40; }),
              "is out of range");
  expectError(editManifest("classes",
                           [](auto& m) {
                             m["classes"] = {"a", "a"};
                           }),
              "distinct, non-empty names");
  expectError(editManifest("metric", [](auto& m) { m["metric"] = "l2"; }), "chi_square");
  expectError(editManifest("index", [](auto& m) { m["index"]["type"] = "hdf5"; }),
              "index type \"hdf5\"");
  expectError(editManifest("nohash", [](auto& m) { m["files_sha256"].erase("index.flann"); }),
              "'index.flann' must be a SHA-256");
  {
    // A label out of range, with its hash updated to match: the check is on the content.
    const fs::path p = fresh("label");
    std::vector<int32_t> labels(50, 0);
    labels[7] = 5;
    writeNpy(p / "labels.npy", {50}, labels);
    nlohmann::json m = nlohmann::json::parse(std::ifstream(p / "manifest.json"));
    m["files_sha256"]["labels.npy"] = sha256File(p / "labels.npy");
    std::ofstream(p / "manifest.json") << m.dump();
    expectError(p, "label 5 is not a class index");
  }
  // The second campaign's stores: files_sha256 naming paths outside the store, zero hashes, no
  // objects, counts that contradict the arrays.
  expectError(editManifest("devzero",
                           [](auto& m) { m["files_sha256"]["/dev/zero"] = std::string(64, '0'); }),
              "names '/dev/zero', which is not a model store file");
  expectError(
      editManifest("dotdot",
                   [](auto& m) { m["files_sha256"]["../labels.npy"] = std::string(64, '0'); }),
      "names '../labels.npy'");
  expectError(editManifest("zerohash",
                           [](auto& m) { m["files_sha256"]["views.npy"] = std::string(64, '0'); }),
              "views.npy does not match its hash");
  expectError(editManifest("shorthash", [](auto& m) { m["files_sha256"]["views.npy"] = "0"; }),
              "'files_sha256' of views.npy is not a SHA-256");
  expectError(editManifest("noobjects", [](auto& m) { m["objects"] = nlohmann::json::array(); }),
              "'objects' must be a non-empty list");
  expectError(editManifest("counts", [](auto& m) { m["objects"][0]["views"] = 20; }),
              "its objects gave 45 views, but it holds 50 signatures");
  expectError(editManifest("swapped",
                           [](auto& m) {
                             m["objects"][0]["views"] = 20;
                             m["objects"][1]["views"] = 30;
                           }),
              "views of object0, but the manifest says it gave 20");
  expectError(editManifest("stranger", [](auto& m) { m["objects"][1]["class"] = "teapot"; }),
              "has class 'teapot', not in 'classes'");
  auto rehashed = [&](const std::string& name, const std::string& file,
                      const std::function<void(const fs::path&)>& write) {
    const fs::path p = fresh(name);
    write(p / file);
    nlohmann::json m = nlohmann::json::parse(std::ifstream(p / "manifest.json"));
    m["files_sha256"][file] = sha256File(p / file);
    std::ofstream(p / "manifest.json") << m.dump();
    return p;
  };
  expectError(rehashed("shortviews", "views.npy",
                       [](const fs::path& f) {
                         writeNpy(f, {49, 5}, std::vector<float>(49 * 5, 0.0f));
                       }),
              "views.npy: must be float32 of shape (50, 5)");
  expectError(rehashed("viewobject", "views.npy",
                       [&](const fs::path& f) {
                         std::vector<float> v = d.views;
                         v[5 * 3] = 7;  // an object the manifest does not have
                         writeNpy(f, {50, 5}, v);
                       }),
              "row 3 does not name one of the manifest's objects");
  expectError(rehashed("relabelled", "labels.npy",
                       [&](const fs::path& f) {
                         std::vector<int32_t> l = d.labels;
                         std::swap(l[0], l[1]);  // counts per class kept, objects contradicted
                         writeNpy(f, {50}, l);
                       }),
              "signature 0 is labelled class1, but it came from object0");
  {
    // An index of other signatures, its hash updated: vantage rebuilds it and compares.
    const fs::path p = fresh("index");
    const fs::path q = fresh("other");
    const ModelStoreData other = randomStore(60, 2, 4);
    ModelStore::write(q, infoFor(2, other), other);
    fs::copy_file(q / "index.flann", p / "index.flann", fs::copy_options::overwrite_existing);
    nlohmann::json m = nlohmann::json::parse(std::ifstream(p / "manifest.json"));
    m["files_sha256"]["index.flann"] = sha256File(p / "index.flann");
    std::ofstream(p / "manifest.json") << m.dump();
    expectError(p, "not the index of these signatures");
    test::writeText(p / "index.flann", "FLANN_INDEX garbage");  // FLANN itself would terminate
    m["files_sha256"]["index.flann"] = sha256File(p / "index.flann");
    std::ofstream(p / "manifest.json") << m.dump();
    expectError(p, "not the index of these signatures");
  }
  const ModelStore ok = ModelStore::load(fresh("ok"));
  EXPECT_THROW(ok.classIndex("teapot"), Error);
  EXPECT_EQ(ok.classIndex("class1"), 1);
}

TEST(Accumulate, ThePixelMeanOfNFramesHasNoiseOverRootN) {
  // The table top seen from 1 m away and 0.85 m above it: the depth error of one frame and of
  // the per-pixel mean of four.
  const View a = renderView("box:0.02x0.02x0.02", 1.0, 0, 1.6, 1);
  std::vector<PointCloud> frames;
  for (uint64_t s = 1; s <= 4; ++s)
    frames.push_back(renderView("box:0.02x0.02x0.02", 1.0, 0, 1.6, s).frame.cloud);
  const PointCloud mean = accumulateFrames(frames);
  ASSERT_TRUE(mean.organized());
  ASSERT_EQ(mean.size(), frames[0].size());
  // Against the noise-free frame, over the table top's pixels.
  training::TrainOptions o = training::trainDefaults();
  o.render.noise.model = NoiseModel::kNone;
  o.render.noise.quantization.enabled = false;
  World w = training::tableWorld(o);
  const RenderedFrame exact = DepthRenderer(w).render(o.camera, a.T, o.render);
  double e1 = 0, e4 = 0;
  int n = 0;
  for (size_t i = 0; i < exact.cloud.size(); ++i) {
    if (exact.object_of_pixel[i] != 1 || !isFinitePoint(exact.cloud.points[i]))
      continue;  // the table top
    bool all = isFinitePoint(mean.points[i]);
    for (const auto& f : frames) all &= isFinitePoint(f.points[i]);
    if (!all) continue;
    const double z = exact.cloud.points[i][2];
    e1 += std::pow(frames[0].points[i][2] - z, 2);
    e4 += std::pow(mean.points[i][2] - z, 2);
    ++n;
  }
  ASSERT_GT(n, 10000);
  // Quantisation to the disparity lattice is not independent between frames, so a little more
  // than 1/√4 remains.
  const double ratio = std::sqrt(e4 / e1);
  EXPECT_LT(ratio, 0.62) << "rms " << std::sqrt(e1 / n) << " → " << std::sqrt(e4 / n);
  EXPECT_GT(ratio, 0.4);
  // Voxel merging: unorganized, no NaN, fewer points than all frames together.
  const PointCloud vox = accumulateFrames(frames, Accumulation::kVoxel, 0.005);
  EXPECT_FALSE(vox.organized());
  EXPECT_EQ(vox.finiteCount(), vox.size());
  EXPECT_LT(vox.size(), 4 * frames[0].finiteCount());
  EXPECT_THROW(accumulateFrames({}), Error);
}

TEST(PrCurves, PrecisionAndRecallByHand) {
  const std::vector<std::string> classes = {"a", "b"};
  training::TestSet t;
  auto sample = [&](int truth, std::vector<int> labels) {
    training::TestSample s;
    s.truth = truth;
    float d = 1;
    for (int l : labels) s.neighbours.push_back({0, l, d++});
    t.samples.push_back(s);
  };
  // K = 1: predictions a, a, b, a (truths a, a, b, b) → precision a 2/3, b 1; recall a 1, b 1/2.
  // K = 3: a, b, b, b → a 1, b 2/3; recall a 1/2, b 1.
  sample(0, {0, 0, 0});
  sample(0, {0, 1, 1});
  sample(1, {1, 1, 1});
  sample(1, {0, 1, 1});
  const training::PrCurves pr = training::prCurves(t, classes, 0, 0, 0.75);
  EXPECT_DOUBLE_EQ(pr.precision[0][0], 2.0 / 3);
  EXPECT_DOUBLE_EQ(pr.precision[1][0], 1.0);
  EXPECT_DOUBLE_EQ(pr.recall[1][0], 0.5);
  EXPECT_DOUBLE_EQ(pr.precision[0][2], 1.0);
  EXPECT_DOUBLE_EQ(pr.precision[1][2], 2.0 / 3);
  EXPECT_DOUBLE_EQ(pr.recall[0][2], 0.5);
  // K = 2: a (1 vote each, nearer is a), a, b, a: as K = 1. No K keeps both above 0.75... K ≥ 3
  // has b at 2/3: the rule falls back to the best lowest precision (2/3 at K = 1).
  EXPECT_EQ(pr.chosen_k, 1);
  EXPECT_NE(pr.k_rule.find("no K keeps precision"), std::string::npos);
  const training::PrCurves lax = training::prCurves(t, classes, 0, 0, 0.6);
  EXPECT_EQ(lax.chosen_k, training::kMaxK);  // every K has both ≥ 2/3 > 0.6
  EXPECT_EQ(lax.confusion[1][0] + lax.confusion[1][1], 2);
}

TEST(Store, TheRulesByHand) {
  // The objects by name, each an error when the catalogue does not know it.
  const ObjectCatalog catalog =
      loadObjectCatalog(test::sourceDir() / "maps/objects.yaml", test::scratchDir());
  const auto two = training::selectObjects(catalog, {"beer", "wood_cube_7_5cm"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].name, "wood_cube_7_5cm");  // in the catalogue's order
  EXPECT_EQ(two[1].name, "beer");
  EXPECT_THROW(training::selectObjects(catalog, {"teapot"}), Error);
  // A training set without signatures, or with an object none of whose views gave one.
  training::TrainingSet ts;
  EXPECT_THROW(training::checkTrainingSet(ts), Error);
  ts.data.signatures.assign(308, 0.0f);
  ts.data.labels = {0};
  ts.objects = {{"beer", "water_bottle", "cylinder", "", 1}, {"can", "can", "cylinder", "", 0}};
  try {
    training::checkTrainingSet(ts);
    ADD_FAILURE() << "an object without signatures passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object can: none of its views"), std::string::npos);
  }
  // K is the curves' choice, with its rule and the test it came from.
  training::PrCurves pr;
  pr.chosen_k = 7;
  pr.k_rule = "the rule";
  ModelStoreInfo info;
  training::chooseK(pr, 5, 100, &info);
  EXPECT_EQ(info.k, 7);
  EXPECT_EQ(info.k_source, "the rule, on 5 rendered test scenes disjoint from training");
  // Never more neighbours than the store holds (K = 25 chosen with 22 signatures made a store
  // every reader refused).
  pr.chosen_k = 25;
  training::chooseK(pr, 5, 22, &info);
  EXPECT_EQ(info.k, 22);
  EXPECT_NE(info.k_source.find("at most the store's 22 signatures"), std::string::npos);
}

TEST(Train, RenderedViewsOfUnseenPosesAreRecognised) {
  VANTAGE_REQUIRE_SHARED_DATA();
  const ObjectCatalog cat =
      loadObjectCatalog(test::sourceDir() / "maps/objects.yaml", test::sharedData() / "objects");
  std::vector<CatalogObject> objects;
  for (const char* n : {"mug", "coke_can", "cracker_box", "bowl"}) objects.push_back(cat.find(n));
  training::TrainOptions o = training::trainDefaults();
  o.azimuths = 12;
  o.distances_m = {1.0, 1.5};
  o.camera_heights_m = {1.2};
  const training::TrainingSet ts = training::renderTrainingSet(objects, o);
  EXPECT_EQ(ts.views, 4 * 12 * 2);
  EXPECT_LT(ts.failed, ts.views / 10) << (ts.failures.empty() ? "" : ts.failures[0]);
  const fs::path dir = test::scratchDir();
  ModelStoreInfo info;
  info.classes = ts.classes;
  info.objects = ts.objects;
  info.k = 3;
  ModelStore::write(dir, info, ts.data);
  const ModelStore store = ModelStore::load(dir);
  // Views the training never had: other bearings, yaws, a distance between its rings, new noise.
  int right = 0, total = 0;
  for (size_t i = 0; i < objects.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      const double az = 0.37 + 2.1 * j, d = 1.25;
      training::TrainOptions t = o;
      t.render.noise.seed = 1000 + 10 * i + j;
      World w = training::tableWorld(t);
      const TriangleMesh mesh = objectMesh(objects[i]);
      Eigen::Affine3d P = Eigen::Affine3d::Identity();
      P.translate(Eigen::Vector3d(0.05, -0.03, t.table_height_m));
      P.rotate(Eigen::AngleAxisd(0.9 * j + 0.2, Eigen::Vector3d::UnitZ()));
      const size_t obj = w.addObject("o", "object:o", mesh, P);
      const Eigen::Vector3d target(0.05, -0.03,
                                   t.table_height_m + mesh.triangleBounds().max.z() / 2);
      const Eigen::Isometry3d T =
          training::lookAt(target + Eigen::Vector3d(d * std::cos(az), d * std::sin(az), 0) +
                               Eigen::Vector3d(0, 0, 1.3 - target.z()),
                           target);
      const RenderedFrame f = DepthRenderer(w).render(t.camera, T, t.render);
      const TabletopSegmentation s =
          segmentTabletop(f.cloud, supportAt(t.segment, T, t.table_height_m, t.table_height_m));
      const auto m = training::matchClusters(s, f.object_of_pixel, {obj}, 0.5);
      for (size_t k = 0; k < m.size(); ++k) {
        if (m[k].object < 0) continue;
        const auto sig = vfhSignature(f.cloud, s.clusters[k]);
        ASSERT_FALSE(sig.empty());
        const Classification c = store.classify(sig.data(), 3);
        right += c.cls == objects[i].cls;
        ++total;
      }
    }
  EXPECT_GE(total, 11);  // each object segmented in (nearly) every view
  EXPECT_GE(right, total - 2) << right << " of " << total << " classified right";
}

}  // namespace
}  // namespace vantage
