// The depth camera and observation against independent truth: rendered depths against the
// analytic plane, the noise against the published formulas (σ measured by a plane fit), the
// disparity lattice, PCD round trips and hostile files, and observe() against hand-placed points
// and against the bake's V on a mapped and baked room.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>

#include "noise_check.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/segment.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

TEST(CameraMount, AgreesWithTheKernelsProjection) {
  CameraMount m;
  m.height_m = 1.2;
  m.floor_height_m = 0.1;
  const Pose2 robot{1.0, 2.0, 0.7};
  const Eigen::Isometry3d T = m.cameraInMap(robot, 5.0);
  EXPECT_NEAR(T.translation().z(), 1.3, 1e-12);
  const kernels::CameraAxes ax = kernels::cameraAxes(0.7, 25.0 * M_PI / 180.0);
  const Eigen::Vector3d p(3.0, 2.5, 0.8);
  double v[3];
  for (int i = 0; i < 3; ++i) v[i] = p[i] - T.translation()[i];
  double u_px, v_px, depth;
  ASSERT_TRUE(kernels::project(m.camera, ax, v, &u_px, &v_px, &depth));
  const Eigen::Vector3d q = T.inverse() * p;  // the point in the optical frame
  EXPECT_NEAR(q.z(), depth, 1e-12);
  EXPECT_NEAR(m.camera.fx_px * q.x() / q.z() + m.camera.cx_px, u_px, 1e-9);
  EXPECT_NEAR(m.camera.fy_px * q.y() / q.z() + m.camera.cy_px, v_px, 1e-9);
}

TEST(NoiseModels, FormulasAtHandComputedPoints) {
  EXPECT_DOUBLE_EQ(axialSigmaM(NoiseModel::kNone, 3.0, 0.3), 0.0);
  EXPECT_NEAR(axialSigmaM(NoiseModel::kNguyen2012, 1.0, 0.0), 0.0012 + 0.0019 * 0.36, 1e-15);
  EXPECT_NEAR(axialSigmaM(NoiseModel::kNguyen2012, 2.0, M_PI / 4), 0.0012 + 0.0019 * 2.56, 1e-15);
  const double t = 70 * M_PI / 180;  // beyond 60°: the angle term
  EXPECT_NEAR(
      axialSigmaM(NoiseModel::kNguyen2012, 2.0, t),
      0.0012 + 0.0019 * 2.56 + 0.0001 * t * t / (std::sqrt(2.0) * std::pow(M_PI / 2 - t, 2)),
      1e-15);
  EXPECT_NEAR(axialSigmaM(NoiseModel::kKhoshelham2012, 5.0, 1.0), 0.035625, 1e-12);
  EXPECT_NEAR(lateralSigmaPx(NoiseModel::kNguyen2012, 0.0), 0.8, 1e-15);
  EXPECT_NEAR(lateralSigmaPx(NoiseModel::kNguyen2012, M_PI / 4), 0.835, 1e-12);
  EXPECT_THROW(parseNoiseModel("kinect"), Error);
  EXPECT_EQ(parseNoiseModel("khoshelham2012"), NoiseModel::kKhoshelham2012);
}

TEST(NoiseModels, DisparityLattice) {
  DisparityQuantization q;
  q.enabled = true;
  // b·f = 43.5 px·m: z = 1 m is disparity 43.5 = 348 steps of 1/8, a lattice depth.
  EXPECT_NEAR(q.quantize(1.0), 1.0, 1e-12);
  // Between two lattice depths, the nearer disparity wins.
  const double z1 = 43.5 / (43.5 - 0.125), z0 = 1.0;
  EXPECT_NEAR(q.quantize(z0 + 0.4 * (z1 - z0)), z0, 1e-12);
  EXPECT_NEAR(q.quantize(z0 + 0.6 * (z1 - z0)), z1, 1e-12);
  EXPECT_NEAR(q.depthStepM(1.0), 1.0 / (8 * 43.5), 1e-15);   // ≈ 2.9 mm (PLATFORM-NOTES)
  EXPECT_NEAR(q.depthStepM(5.0), 25.0 / (8 * 43.5), 1e-12);  // ≈ 7 cm
  DisparityQuantization off;
  EXPECT_DOUBLE_EQ(off.quantize(1.2345), 1.2345);
}

TEST(Render, NoiseFreeDepthsAreTheAnalyticPlane) {
  for (const double angle : {0.0, 40.0}) {
    test::WallScene s(2.0, angle);
    const DepthRenderer r(s.world);
    const RenderedFrame f = r.render(s.mount.camera, s.pose(), {});
    ASSERT_EQ(f.cloud.width, 640);
    ASSERT_EQ(f.cloud.height, 480);
    EXPECT_EQ(f.returns, 640 * 480);
    const double a = angle * M_PI / 180.0;
    // The plane in the optical frame (x right = −y_map, z forward = x_map):
    // cos a·(x_map − d) + sin a·y_map = 0 → z = d·cos a / (cos a − sin a·(−x/z)).
    double worst = 0;
    for (int v = 0; v < 480; v += 7)
      for (int u = 0; u < 640; u += 7) {
        const auto& p = f.cloud.points[static_cast<size_t>(v) * 640 + u];
        const double xn = (u - 319.5) / 525.0;
        const double z = 2.0 * std::cos(a) / (std::cos(a) - std::sin(a) * xn);
        worst = std::max(worst, std::abs(p[2] - z));
        EXPECT_NEAR(p[0], xn * p[2], 1e-5);
        EXPECT_NEAR(p[1], (v - 239.5) / 525.0 * p[2], 1e-5);
      }
    EXPECT_LT(worst, 2e-4) << "angle " << angle;
    EXPECT_EQ(f.object_of_pixel[240 * 640 + 320], 0);
  }
}

TEST(Render, ImageRowsGrowDownwardsOntoTheFloor) {
  // An absolute check of the optical frame: a level camera 1 m above an endless floor sees the
  // floor in the lower half of the image only (y down), at depth h·f_y / (v − c_y).
  World w;
  w.addObject("floor", "floor", makeBox({200, 200, 0.1}),
              Eigen::Affine3d(Eigen::Translation3d(0, 0, -0.05)));
  CameraMount m;
  m.pitch_down_deg = 0;
  m.camera.max_range_m = 10;
  const RenderedFrame f =
      DepthRenderer(w).render(m.camera, m.cameraInMap(Pose2{0, 0, 0.3}), RenderOptions{});
  for (int v = 0; v < 480; v += 20) {
    const auto& p = f.cloud.points[static_cast<size_t>(v) * 640 + 100];
    const double expected = 525.0 / (v - 239.5);
    if (v < 240 || expected > 10) {
      EXPECT_FALSE(isFinitePoint(p)) << "row " << v;
    } else {
      ASSERT_TRUE(isFinitePoint(p)) << "row " << v;
      EXPECT_NEAR(p[2], expected, 1e-3 * expected) << "row " << v;
      EXPECT_GT(p[1], 0.0f);  // y down: the floor is below the optical axis
    }
  }
  EXPECT_THROW(DepthRenderer(w).render(m.camera, m.cameraInMap(Pose2{NAN, 0, 0}), {}), Error);
}

TEST(Render, NoReturnAtGrazingIncidenceOrOutOfRange) {
  {
    test::WallScene s(2.0, 80.0);
    RenderOptions o;
    o.max_incidence_deg = 85.0;
    const RenderedFrame f = DepthRenderer(s.world).render(s.mount.camera, s.pose(), o);
    EXPECT_TRUE(isFinitePoint(f.cloud.points[240 * 640 + 320]));
    o.max_incidence_deg = 75.0;
    const RenderedFrame g = DepthRenderer(s.world).render(s.mount.camera, s.pose(), o);
    EXPECT_FALSE(isFinitePoint(g.cloud.points[240 * 640 + 320]));
    EXPECT_GT(g.grazing, 0);
  }
  test::WallScene far(4.5, 0.0);
  far.mount.camera.max_range_m = 4.0;
  const RenderedFrame f = DepthRenderer(far.world).render(far.mount.camera, far.pose(), {});
  EXPECT_EQ(f.returns, 0);
  EXPECT_EQ(f.out_of_range, 640 * 480);
}

TEST(Render, MeasuredAxialNoiseMatchesThePublishedFormulas) {
  for (const double d : {0.5, 1.0, 2.0, 4.0})
    for (const double angle : {0.0, 30.0, 60.0}) {
      const auto [got, want] = test::measuredSigma(NoiseModel::kNguyen2012, d, angle);
      EXPECT_NEAR(got, want, 0.1 * want) << "nguyen2012 at " << d << " m, " << angle << "°";
    }
  for (const double d : {1.0, 3.0}) {
    const auto [got, want] = test::measuredSigma(NoiseModel::kKhoshelham2012, d, 0.0);
    EXPECT_NEAR(got, want, 0.1 * want) << "khoshelham2012 at " << d << " m";
  }
}

TEST(Render, QuantisedDepthsLieOnTheDisparityLattice) {
  for (const double d : {0.5, 1.0, 3.0}) {
    const auto [step, want] = test::measuredDepthStep(d);
    EXPECT_NEAR(step, want, 0.1 * want) << "at " << d << " m";
  }
}

TEST(Render, SeededAndIndependentOfTheThreadCount) {
  test::WallScene s(2.0, 20.0);
  RenderOptions o;
  o.noise.model = NoiseModel::kNguyen2012;
  o.noise.quantization.enabled = true;
  o.noise.seed = 42;
  const DepthRenderer r(s.world);
  const RenderedFrame a = r.render(s.mount.camera, s.pose(), o);
  RenderedFrame one;
  tbb::task_arena(1).execute([&] { one = r.render(s.mount.camera, s.pose(), o); });
  EXPECT_EQ(0, std::memcmp(a.cloud.points.data(), one.cloud.points.data(),
                           a.cloud.points.size() * sizeof(a.cloud.points[0])));
  o.noise.seed = 43;
  const RenderedFrame b = r.render(s.mount.camera, s.pose(), o);
  EXPECT_NE(0, std::memcmp(a.cloud.points.data(), b.cloud.points.data(),
                           a.cloud.points.size() * sizeof(a.cloud.points[0])));
}

TEST(Pcd, RoundTripsOrganizedCloudsWithNaNsAndViewpoint) {
  test::WallScene s(1.5, 10.0);
  s.world.addObject("post", "wall", makeBox({0.1, 0.1, 3}), Eigen::Affine3d::Identity());
  PointCloud c = toMapFrame(DepthRenderer(s.world).render(s.mount.camera, s.pose(), {}).cloud,
                            s.mount.cameraInMap(Pose2{0.3, -0.2, 0.4}));
  c.points[5] = {NAN, NAN, NAN};
  const fs::path dir = test::scratchDir();
  for (const auto enc :
       {PcdEncoding::kBinaryCompressed, PcdEncoding::kBinary, PcdEncoding::kAscii}) {
    const fs::path p = dir / ("c" + std::to_string(static_cast<int>(enc)) + ".pcd");
    writePcd(p, c, enc);
    const PointCloud r = readPcd(p);
    ASSERT_EQ(r.width, 640);
    ASSERT_EQ(r.height, 480);
    ASSERT_EQ(r.points.size(), c.points.size());
    EXPECT_TRUE(r.sensor_pose.isApprox(c.sensor_pose, 1e-6));
    size_t same = 0;
    for (size_t i = 0; i < c.points.size(); ++i) {
      const auto &a = c.points[i], &b = r.points[i];
      if (!isFinitePoint(a))
        same += !isFinitePoint(b);
      else
        same += std::abs(a[0] - b[0]) < 1e-6 && std::abs(a[1] - b[1]) < 1e-6 &&
                std::abs(a[2] - b[2]) < 1e-6;
    }
    EXPECT_EQ(same, c.points.size());
  }
}

/// readPcd's message for `text` written as a file, or "" when it reads.
std::string pcdError(const std::string& text, const std::string& name) {
  const fs::path p = test::scratchDir() / name;
  std::ofstream(p, std::ios::binary) << text;
  try {
    readPcd(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Pcd, HostileFilesGetOneClearMessage) {
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  EXPECT_NE(pcdError("hello", "a.pcd").find("not a readable PCD"), std::string::npos);
  EXPECT_NE(pcdError("# .PCD v0.7\nVERSION 0.7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\n"
                     "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n3\n",
                     "b.pcd")
                .find("no float x, y, z fields (fields: intensity)"),
            std::string::npos);
  EXPECT_NE(pcdError(head + "WIDTH 1000\nHEIGHT 1000\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000\n"
                            "DATA binary\nabc",
                     "c.pcd")
                .find("shorter than its header"),
            std::string::npos);
  EXPECT_NE(pcdError(head + "WIDTH 100000\nHEIGHT 100000\nVIEWPOINT 0 0 0 1 0 0 0\n"
                            "POINTS 10000000000\nDATA binary\n",
                     "d.pcd")
                .find("10000000000 points, more than the 50 million"),  // before PCL allocates
            std::string::npos);                                         // 120 GB for it
  // PCL allocates at every POINTS line: a later, smaller one does not undo a huge one (fuzz_pcd
  // in CI, 700 GB); and a header without DATA is refused before PCL reads it at all.
  EXPECT_NE(pcdError(head + "WIDTH 1\nHEIGHT 1\nPOINTS 44278190080\nPOINTS 1\nDATA ascii\n1 2 3\n",
                     "d4.pcd")
                .find("44278190080 points, more than the 50 million"),
            std::string::npos);
  EXPECT_NE(pcdError(head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n1 2 3\n", "d5.pcd")
                .find("its header has no DATA line"),
            std::string::npos);
  // PCL reads "-1" into its unsigned point count as 2^32 - 1.
  EXPECT_NE(
      pcdError(head + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS -1\nDATA ascii\n1 2 3\n",
               "d3.pcd")
          .find("POINTS holds '-1', not a count"),
      std::string::npos);
  EXPECT_NE(pcdError(head + "WIDTH 10000\nHEIGHT 10000\nVIEWPOINT 0 0 0 1 0 0 0\n"
                            "POINTS 100000000\nDATA binary\n",
                     "d2.pcd")
                .find("more than the 50 million"),
            std::string::npos);
  EXPECT_NE(pcdError("", "e.pcd").find("not a readable PCD"), std::string::npos);
  // A COUNT whose size × count wraps PCL's 32-bit point size (it crashed PCL's binary reader).
  EXPECT_NE(pcdError("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\n"
                     "COUNT 1 1 1 1073741824\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                     "POINTS 2\nDATA binary\n" +
                         std::string(64, '\0'),
                     "h.pcd")
                .find("COUNT outside 1 to 65536"),
            std::string::npos);
  // ASCII bodies that PCL would silently fill with zeros.
  const std::string three =
      head + "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";
  EXPECT_NE(pcdError(three + "1 2 3\n1 2 3\n1 2\n", "i.pcd").find("row 3 has 2 values"),
            std::string::npos);
  EXPECT_NE(pcdError(three + "1 2 3\nabc def ghi\n1 2 3\n", "j.pcd").find("not a decimal number"),
            std::string::npos);
  EXPECT_NE(pcdError(three + "1 2 3\n", "k.pcd").find("the body has 1 rows"), std::string::npos);
  EXPECT_EQ(pcdError(three + "1 2 3\nnan nan nan\n-1e-3 2.5 3\n", "l.pcd"), "");
  EXPECT_NE(pcdError(head + "WIDTH 5000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5000000\n"
                            "DATA ascii\n1 2 3\n",
                     "g.pcd")
                .find("rows, the header 5000000 (truncated?)"),
            std::string::npos);
  // The second campaign's: more ASCII rows than declared (PCL ignores the rest), hexadecimal
  // floats (strtod reads them, no PCD writer writes them), a binary body longer than declared.
  EXPECT_NE(pcdError(three + "1 2 3\n1 2 3\n1 2 3\n4 5 6\n", "m.pcd")
                .find("more rows than the header's 3"),
            std::string::npos);
  EXPECT_EQ(pcdError(three + "1 2 3\n1 2 3\n1 2 3\n\n# a comment\n", "m2.pcd"), "");
  EXPECT_NE(pcdError(three + "1 2 3\n0x1p3 2 3\n1 2 3\n", "n.pcd")
                .find("row 2 holds '0x1p3', not a decimal number"),
            std::string::npos);
  const std::string bin =
      head + "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  EXPECT_EQ(pcdError(bin + std::string(24, '\0'), "o.pcd"), "");
  EXPECT_NE(pcdError(bin + std::string(36, '\0'), "p.pcd")
                .find("12 bytes longer than its header's 2 binary points"),
            std::string::npos);
  // Header lines that disagree are named (PCL's reader only says it failed).
  const std::string tail = "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(pcdError("VERSION 0.7\nSIZE 4 4 4\nTYPE F F F\n" + tail, "q1.pcd")
                .find("its header has no FIELDS line"),
            std::string::npos);
  EXPECT_NE(pcdError("FIELDS x y z\nSIZE 4 4\nTYPE F F F\n" + tail, "q2.pcd")
                .find("SIZE lists 2 values for 3 FIELDS"),
            std::string::npos);
  EXPECT_NE(
      pcdError("FIELDS x y z\nSIZE 4 4 4\n" + tail, "q3.pcd").find("its header has no TYPE line"),
      std::string::npos);
  EXPECT_NE(pcdError("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\n" + tail, "q4.pcd")
                .find("TYPE 'Q' is not F, I or U"),
            std::string::npos);
  EXPECT_NE(pcdError("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + tail, "q5.pcd")
                .find("a TYPE F field of SIZE 2"),
            std::string::npos);
  EXPECT_NE(pcdError("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\n" + tail, "q6.pcd")
                .find("COUNT lists 2 values for 3 FIELDS"),
            std::string::npos);
  EXPECT_NE(
      pcdError("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n", "q7.pcd")
          .find("its header has no WIDTH line"),
      std::string::npos);
  EXPECT_NE(pcdError("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA text\n1 2 3\n",
                     "q8.pcd")
                .find("DATA 'text' is not ascii, binary or binary_compressed"),
            std::string::npos);
  EXPECT_EQ(pcdError("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + tail, "q9.pcd"), "");
  // An empty but well-formed cloud reads (observe() says what is wrong with it).
  EXPECT_EQ(pcdError(head + "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n",
                     "f.pcd"),
            "");
}

TEST(Pcd, ReadsTheRealKinectFrames) {
  VANTAGE_REQUIRE_SHARED_DATA();
  const PointCloud c = readPcd(test::sharedData() / "pcd_tabletop/mosd/learn0.pcd");
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_GT(c.finiteCount(), 10000u);
  EXPECT_LT(c.finiteCount(), c.size());
  const PointCloud t =
      readPcd(test::sharedData() / "pcd_tabletop/pcl_test/table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(t.finiteCount(), 209280u);  // SOURCES.md
  // Every real cloud in the shared data reads: the checks refuse damage, not real files.
  int read = 0;
  for (const auto& e : fs::recursive_directory_iterator(test::sharedData()))
    if (e.path().extension() == ".pcd") {
      EXPECT_NO_THROW(readPcd(e.path())) << e.path();
      ++read;
    }
  EXPECT_GE(read, 20);
}

/// The test room mapped and baked once (the real pipeline), with its world.
struct BakedRoom {
  World world;
  std::unique_ptr<Bundle> bundle;
  fs::path dir;
  static BakedRoom& get() {
    static BakedRoom r;
    return r;
  }
  ~BakedRoom() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }

 private:
  BakedRoom() {
    // One folder per process: CTest runs each test in its own process, several at once.
    dir = fs::temp_directory_path() / "vantage-tests" /
          ("perception-room-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    world = loadWorld(test::sourceDir() / "tests/data/room.yaml");
    const MapResult m = buildMap(world, MapOptions{});
    writeOctoMap(*m.tree, dir / "room.bt", true);
    Semantics sem;
    sem.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
    const fs::path sem_path = dir / "sem.yaml";
    std::ofstream(sem_path) << "semantics for the test\n";
    BakeOptions bo;
    const BakeResult br = bake(VoxelMap::fromOcTree(*m.tree), sem, bo);
    writeBundle(dir / "bundle", br, bo,
                bundle::provenanceFor(dir / "room.bt", sem_path, {"test"}, "test"), true);
    bundle = std::make_unique<Bundle>(Bundle::load(dir / "bundle"));
  }
};

TEST(Observe, MarksExactlyTheCellsHandPlacedPointsLieOn) {
  const Bundle& b = *BakedRoom::get().bundle;
  ASSERT_GT(b.cells(), 100);
  const CloudObserver obs(b);
  const float* t = b.targets.as<float>();
  // A registered cloud (map frame, VIEWPOINT = a camera over the table's middle looking down
  // onto it from 1.5 m): points on cells 0, 10, 20 (two each), one point 0.2 m above cell 30,
  // NaNs, and one point off the map.
  PointCloud c;
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
  cam.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z down
  cam.translation() = Eigen::Vector3d(t[0], t[1], t[2] + 1.5);
  c.sensor_pose = cam;
  for (const int k : {0, 10, 20})
    for (int rep = 0; rep < 2; ++rep)
      c.points.push_back({t[4 * k] + 0.01f * rep, t[4 * k + 1], t[4 * k + 2] + 0.01f});
  c.points.push_back({t[4 * 30], t[4 * 30 + 1], t[4 * 30 + 2] + 0.2f});
  c.points.push_back({NAN, NAN, NAN});
  c.points.push_back({NAN, 1.0f, 1.0f});
  c.points.push_back({-50.0f, -50.0f, t[2] + 1.0f});  // off the map but within the depth range?
  c.width = static_cast<int32_t>(c.points.size());
  c.height = 1;
  std::vector<uint8_t> explored(static_cast<size_t>(b.cells()), 0);
  explored[10] = 1;
  const Observation o = obs.observe(c, Eigen::Isometry3d::Identity(), explored);
  EXPECT_EQ(o.seen_cells, (std::vector<int32_t>{0, 10, 20}));
  EXPECT_EQ(o.new_cells, (std::vector<int32_t>{0, 20}));
  EXPECT_NEAR(o.new_area_m2, 2 * b.cellArea(), 1e-12);
  EXPECT_EQ(o.used, 6);
  EXPECT_EQ(o.off_container, 1);
  EXPECT_EQ(o.non_finite, 2);
  EXPECT_EQ(o.off_map + o.out_of_range, 1);
  EXPECT_TRUE(o.problem.empty()) << o.problem;
  // Two points per cell needed: the same three cells; three: none, and a warning.
  ObserveOptions two;
  two.min_points_per_cell = 2;
  EXPECT_EQ(CloudObserver(b, two).observe(c, Eigen::Isometry3d::Identity(), {}).seen_cells.size(),
            3u);
  two.min_points_per_cell = 3;
  const Observation none = CloudObserver(b, two).observe(c, Eigen::Isometry3d::Identity(), {});
  EXPECT_TRUE(none.seen_cells.empty());
}

TEST(Observe, ShelfBoardsStackedInOneColumnAreSeparateCells) {
  ContainerCells cells;
  cells.width = 4;
  cells.height = 2;
  cells.resolution_m = 0.05;
  cells.tops = {{0.025f, 0.025f, 0.55f}, {0.025f, 0.025f, 1.0f}, {0.125f, 0.025f, 0.55f}};
  const CloudObserver obs(cells, kernels::PinholeCamera{});
  EXPECT_EQ(obs.cellAt(0.01, 0.01, 0.52), 0);   // the lower board
  EXPECT_EQ(obs.cellAt(0.01, 0.01, 0.98), 1);   // the upper board, same column
  EXPECT_EQ(obs.cellAt(0.01, 0.01, 0.75), -1);  // between them
  EXPECT_EQ(obs.cellAt(0.11, 0.04, 0.56), 2);
  EXPECT_EQ(obs.cellAt(0.07, 0.04, 0.55), -1);   // a column without cells
  EXPECT_EQ(obs.cellAt(-0.01, 0.04, 0.55), -1);  // off the grid
  cells.tops.push_back({1.0f, 0.0f, 0.5f});
  EXPECT_THROW(CloudObserver(cells, kernels::PinholeCamera{}), Error);
}

TEST(Observe, SaysWhatIsWrongWithAnImpossibleCloud) {
  const Bundle& b = *BakedRoom::get().bundle;
  const CloudObserver obs(b);
  const Eigen::Isometry3d T = b.cameraPose(0);
  PointCloud empty;
  EXPECT_NE(obs.observe(empty, T, {}).problem.find("empty"), std::string::npos);
  PointCloud nan;
  nan.points.assign(100, {NAN, NAN, NAN});
  EXPECT_NE(obs.observe(nan, T, {}).problem.find("NaN"), std::string::npos);
  PointCloud mm;  // a frame in millimetres
  mm.points.assign(100, {100.0f, 50.0f, 2000.0f});
  EXPECT_NE(obs.observe(mm, T, {}).problem.find("millimetres"), std::string::npos);
  PointCloud behind;
  behind.points.assign(100, {0.0f, 0.0f, 2.0f});
  Eigen::Isometry3d far = T;
  far.translation() += Eigen::Vector3d(100, 100, 0);
  EXPECT_NE(obs.observe(behind, far, {}).problem.find("no point falls on the map"),
            std::string::npos);
  EXPECT_THROW(obs.observe(behind, T, std::vector<uint8_t>(3, 0)), Error);
}

TEST(Observe, NoiseFreeFramesAgreeWithTheBakesV) {
  const BakedRoom& room = BakedRoom::get();
  const Bundle& b = *room.bundle;
  const DepthRenderer r(room.world);
  const CloudObserver obs(b);
  size_t inter = 0, uni = 0, rows = 0;
  for (int64_t v = 0; v < b.viewpoints(); v += 37) {
    const std::vector<int32_t> baked = b.visibility().row(v);
    if (baked.empty()) continue;
    ++rows;
    const Eigen::Isometry3d T = b.cameraPose(v);
    const RenderedFrame f = r.render(b.manifest.camera.camera, T, {});
    const Observation o = obs.observe(f.cloud, T, {});
    std::vector<int32_t> i, u;
    std::set_intersection(baked.begin(), baked.end(), o.seen_cells.begin(), o.seen_cells.end(),
                          std::back_inserter(i));
    std::set_union(baked.begin(), baked.end(), o.seen_cells.begin(), o.seen_cells.end(),
                   std::back_inserter(u));
    inter += i.size();
    uni += u.size();
  }
  ASSERT_GT(rows, 10u);
  const double j = static_cast<double>(inter) / uni;
  std::cout << "noise-free rendered vs V over " << rows << " views: Jaccard " << j << "\n";
  EXPECT_GT(j, 0.85);
}

TEST(Observe, AnUnorganizedCopyObservesTheSame) {
  const BakedRoom& room = BakedRoom::get();
  const Bundle& b = *room.bundle;
  int64_t v = 0;
  while (b.visibility().count(v) < 50) ++v;
  const Eigen::Isometry3d T = b.cameraPose(v);
  RenderOptions o;
  o.noise.model = NoiseModel::kNguyen2012;
  const RenderedFrame f = DepthRenderer(room.world).render(b.manifest.camera.camera, T, o);
  PointCloud flat;  // the finite points, in another order
  for (const auto& p : f.cloud.points)
    if (isFinitePoint(p)) flat.points.push_back(p);
  std::reverse(flat.points.begin(), flat.points.end());
  flat.width = static_cast<int32_t>(flat.points.size());
  flat.height = 1;
  const CloudObserver obs(b);
  EXPECT_EQ(obs.observe(flat, T, {}).seen_cells, obs.observe(f.cloud, T, {}).seen_cells);
  EXPECT_GT(obs.observe(flat, T, {}).seen_cells.size(), 20u);
}

TEST(Objects, StandOnContainersAndNowhereElse) {
  World w = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  Semantics sem;
  sem.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  const ObjectPlacer placer(w, sem, 0.0);
  ObjectCatalog cat =
      loadObjectCatalog(test::sourceDir() / "maps/objects.yaml", test::sharedData() / "objects");
  const CatalogObject box = cat.find("box:0.1x0.1x0.2");
  const PlacedObject p = placer.place(&w, box, 1.0, 2.0, 0.3);
  EXPECT_NEAR(p.z_m, 0.75, 1e-4);  // the table top (0.725 + 0.025)
  EXPECT_EQ(p.support, "table");
  const Aabb bb = w.objects[p.world_object].bounds;
  EXPECT_NEAR(bb.min.z(), 0.75, 1e-4);
  EXPECT_NEAR(bb.max.z(), 0.95, 1e-4);
  EXPECT_THROW(placer.place(&w, box, 2.5, 1.5, 0), Error);    // the floor
  EXPECT_THROW(placer.place(&w, box, 3.0, 0.5, 0), Error);    // the cabinet (1.0 m, no band)
  EXPECT_THROW(placer.place(&w, box, 50.0, 50.0, 0), Error);  // nothing there
  // Under a ceiling (the shared small house has one), and on a lower board from just above it.
  World roofed = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  roofed.addObject("roof", "ceiling", makeBox({5, 4, 0.1}),
                   Eigen::Affine3d(Eigen::Translation3d(2, 1.5, 2.45)));
  roofed.addObject("board", "shelf", makeBox({0.5, 0.3, 0.02}),
                   Eigen::Affine3d(Eigen::Translation3d(3.6, 2.5, 0.99)));  // top at 1.0
  roofed.addObject("low_board", "shelf", makeBox({0.5, 0.3, 0.02}),
                   Eigen::Affine3d(Eigen::Translation3d(3.6, 2.5, 0.64)));  // top at 0.65
  const ObjectPlacer under_roof(roofed, sem, 0.0);
  EXPECT_NEAR(under_roof.place(&roofed, box, 1.0, 2.0, 0).z_m, 0.75, 1e-4);
  // The board at 1.0 m is in no band of these semantics: the object goes to the board below.
  EXPECT_NEAR(under_roof.place(&roofed, box, 3.6, 2.5, 0).z_m, 0.65, 1e-4);
  EXPECT_NEAR(under_roof.place(&roofed, box, 3.6, 2.5, 0, 0.7).z_m, 0.65, 1e-4);
  EXPECT_THROW(cat.find("teapot"), Error);
  EXPECT_THROW(objectMesh(cat.find("box:0x1x1")), Error);
  EXPECT_THROW(parseObjectRequest("mug"), Error);
  EXPECT_THROW(parseObjectRequest("mug@1"), Error);
  EXPECT_THROW(parseObjectRequest("mug@#x"), Error);
  const ObjectRequest r = parseObjectRequest("mug@#12,1.5");
  EXPECT_TRUE(r.by_cell);
  EXPECT_EQ(r.cell, 12);
  EXPECT_DOUBLE_EQ(r.yaw_rad, 1.5);
}

TEST(Objects, EveryCatalogueMeshStandsUprightAtItsPublishedSize) {
  VANTAGE_REQUIRE_SHARED_DATA();
  const ObjectCatalog cat =
      loadObjectCatalog(test::sourceDir() / "maps/objects.yaml", test::sharedData() / "objects");
  // Heights from ../shared/data/SOURCES.md (cm); others: a tabletop object 3-30 cm tall.
  const std::map<std::string, double> height_cm = {
      {"mug", 7.2},       {"coke_can", 12.4},        {"plastic_cup", 13.0},
      {"beer", 23.0},     {"master_chef_can", 14.0}, {"mustard_bottle", 19.1},
      {"foam_brick", 5.0}};
  for (const auto& o : cat.objects) {
    const TriangleMesh m = objectMesh(o);
    const Aabb b = m.triangleBounds();
    EXPECT_NEAR(b.min.z(), 0.0, 1e-6) << o.name;
    EXPECT_NEAR(b.min.x() + b.max.x(), 0.0, 1e-6) << o.name;
    const double h = b.max.z() - b.min.z();
    const double wide = std::max(b.max.x() - b.min.x(), b.max.y() - b.min.y());
    if (height_cm.count(o.name)) {
      EXPECT_NEAR(h, height_cm.at(o.name) / 100, 0.1 * height_cm.at(o.name) / 100) << o.name;
    }
    EXPECT_GT(h, 0.03) << o.name;
    EXPECT_LT(h, 0.30) << o.name;
    EXPECT_LT(wide, 0.30) << o.name;
  }
}

TEST(Segment, RenderedObjectsOnATableAreTheClusters) {
  // Independent truth: the renderer says which world object each pixel saw.
  World w = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  Semantics sem;
  sem.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  const ObjectPlacer placer(w, sem, 0.0);
  ObjectCatalog cat;
  const size_t box = placer.place(&w, cat.find("box:0.08x0.06x0.15"), 0.85, 2.0, 0.4).world_object;
  const size_t can = placer.place(&w, cat.find("cylinder:0.035x0.12"), 1.15, 1.95, 0).world_object;
  CameraMount m;
  const Eigen::Isometry3d T = m.cameraInMap(Pose2{2.2, 2.0, M_PI});  // 1.2 m from the table
  RenderOptions o;
  o.noise.model = NoiseModel::kNguyen2012;
  o.noise.quantization.enabled = true;
  const RenderedFrame f = DepthRenderer(w).render(m.camera, T, o);
  SegmentOptions so;
  const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  so.up = std::array<double, 3>{up.x(), up.y(), up.z()};
  // The floor is the larger plane in this view: RANSAC alone takes it.
  EXPECT_NEAR(segmentTabletop(f.cloud, so).plane[3], 1.0, 0.01);
  so.max_plane_distance_m = 0.7;  // containers are 0.3-0.9 m high, the camera at 1.0 m
  const TabletopSegmentation s = segmentTabletop(f.cloud, so);
  ASSERT_TRUE(s.plane_found) << s.problem;
  // The table top (0.75 m) seen from the camera at 1.0 m: 0.25 m away.
  EXPECT_NEAR(s.plane[3], 0.25, 0.01);
  ASSERT_EQ(s.clusters.size(), 2u);
  for (const size_t obj : {box, can}) {
    int64_t truth = 0;
    for (const int32_t p : f.object_of_pixel) truth += p == static_cast<int32_t>(obj);
    double best = 0;
    for (const auto& c : s.clusters) {
      int64_t inter = 0;
      for (const int32_t i : c)
        inter += f.object_of_pixel[static_cast<size_t>(i)] == static_cast<int32_t>(obj);
      best = std::max(best, static_cast<double>(inter) / (c.size() + truth - inter));
    }
    EXPECT_GT(best, 0.8) << w.objects[obj].name;
  }
  // The same frame through PCL's Euclidean clustering (unorganized) finds the same two.
  so.organized = false;
  EXPECT_EQ(segmentTabletop(f.cloud, so).clusters.size(), 2u);
  // Without a plane: a clear problem, no clusters.
  PointCloud few;
  few.points = {{0, 0, 1}, {0, 0, 1}};
  EXPECT_FALSE(segmentTabletop(few).plane_found);
  SegmentOptions bad;
  bad.plane_threshold_m = -1;
  EXPECT_THROW(segmentTabletop(f.cloud, bad), Error);
}

TEST(Segment, AnObjectCutInTwoByAnOccluderIsOneCluster) {
  World w = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  Semantics sem;
  sem.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  const ObjectPlacer placer(w, sem, 0.0);
  ObjectCatalog cat;
  // A can behind a thin, tall post, as the camera sees them: two arcs of one footprint.
  const size_t box = placer.place(&w, cat.find("cylinder:0.05x0.12"), 0.8, 2.0, 0).world_object;
  placer.place(&w, cat.find("cylinder:0.008x0.25"), 1.1, 2.0, 0);
  CameraMount m;
  const Eigen::Isometry3d T = m.cameraInMap(Pose2{2.0, 2.0, M_PI});
  const RenderedFrame f = DepthRenderer(w).render(m.camera, T, {});
  SegmentOptions so;
  const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  so.up = std::array<double, 3>{up.x(), up.y(), up.z()};
  so.max_plane_distance_m = 0.7;
  EXPECT_EQ(segmentTabletop(f.cloud, so).clusters.size(), 2u);  // the can (merged), the post
  so.merge_gap_m = 0;
  EXPECT_EQ(segmentTabletop(f.cloud, so).clusters.size(), 3u);  // the can in two pieces
  so.merge_gap_m = SegmentOptions{}.merge_gap_m;
  const TabletopSegmentation s = segmentTabletop(f.cloud, so);
  int64_t truth = 0, inter = 0;
  for (const int32_t p : f.object_of_pixel) truth += p == static_cast<int32_t>(box);
  for (const int32_t i : s.clusters[0])
    inter += f.object_of_pixel[static_cast<size_t>(i)] == static_cast<int32_t>(box);
  // (The can's lowest 1.5 cm are below the prism: IoU a little under 1.)
  EXPECT_GT(static_cast<double>(inter) / (s.clusters[0].size() + truth - inter), 0.8);
}

TEST(Segment, FindsTheBoxesOfARealKinectFrame) {
  VANTAGE_REQUIRE_SHARED_DATA();
  PointCloud c = readPcd(test::sharedData() / "pcd_tabletop/mosd/learn0.pcd");
  const TabletopSegmentation s = segmentTabletop(c);
  ASSERT_TRUE(s.plane_found);
  EXPECT_EQ(s.clusters.size(), 2u);  // two boxes (labels 20 and 30: bench/eval_segmentation)
}

}  // namespace
}  // namespace vantage
