// Primitives against hand-computed geometry; mesh loading with Gazebo's conventions, checked
// against the figures in shared/data/SOURCES.md.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <map>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/world.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

TEST(Primitives, BoundsAndClosedSurfaces) {
  const TriangleMesh box = makeBox({2, 1, 0.5});
  EXPECT_EQ(box.triangles.size(), 12u);
  const Aabb b = box.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(-1, -0.5, -0.25)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(1, 0.5, 0.25)));
  const Aabb c = makeCylinder(0.3, 1.0).triangleBounds();
  EXPECT_NEAR(c.max.x(), 0.3, 1e-6);
  EXPECT_NEAR(c.max.z(), 0.5, 1e-6);
  const Aabb s = makeSphere(0.31).triangleBounds();
  EXPECT_NEAR(s.max.z(), 0.31, 1e-6);
  EXPECT_NEAR(s.min.z(), -0.31, 1e-6);
  // Every edge of a closed surface is shared by exactly two triangles.
  for (const TriangleMesh& m : {box, makeCylinder(0.3, 1.0), makeSphere(0.5)}) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const auto& t : m.triangles)
      for (int e = 0; e < 3; ++e) ++edges[std::minmax(t[e], t[(e + 1) % 3])];
    for (const auto& [edge, n] : edges) EXPECT_EQ(n, 2);
  }
}

TEST(Mesh, AppendAppliesScaleThenPoseAndIgnoresStrayVertices) {
  TriangleMesh unit = makeBox({1, 1, 1});
  unit.vertices.push_back({100, 100, 100});  // unreferenced: must not enter the bounds
  TriangleMesh world;
  const Eigen::Affine3d T = Eigen::Affine3d(poseToTransform({10, 0, 1, 0, 0, 0})) *
                            Eigen::Scaling(Eigen::Vector3d(2, 4, 1));
  world.append(unit, T);
  const Aabb b = world.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(9, -2, 0.5)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(11, 2, 1.5)));
}

// Issue 14, class 5: appending reserved exactly the new size each time, so loading N objects
// copied the mesh N times (40 k objects took 22 s). Counted, not timed: the vectors must move
// O(log N) times, as geometric growth does.
TEST(Mesh, AppendingManyObjectsMovesTheBuffersLogarithmicallyOften) {
  const TriangleMesh box = makeBox({1, 1, 1});
  TriangleMesh world;
  int vertex_moves = 0, triangle_moves = 0;
  const void* v = nullptr;
  const void* t = nullptr;
  for (int i = 0; i < 100000; ++i) {
    world.append(box, Eigen::Affine3d(Eigen::Translation3d(i, 0, 0)));
    vertex_moves += world.vertices.data() != v;
    triangle_moves += world.triangles.data() != t;
    v = world.vertices.data();
    t = world.triangles.data();
  }
  EXPECT_EQ(world.triangles.size(), 100000 * box.triangles.size());
  EXPECT_LE(vertex_moves, 40);  // log2(800 k) ≈ 20 with doubling
  EXPECT_LE(triangle_moves, 40);
}

TEST(Mesh, ObjCubeLoadsExactly) {
  const TriangleMesh& m = loadMeshFile(test::sourceDir() / "tests/data/cube.obj");
  EXPECT_EQ(m.triangles.size(), 12u);  // quads triangulated
  const Aabb b = m.triangleBounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(-0.5, -0.5, 0)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(0.5, 0.5, 1)));
}

TEST(Mesh, BrokenAndMissingFilesThrow) {
  EXPECT_THROW(loadMeshFile(test::sourceDir() / "tests/data/broken.obj"), Error);
  EXPECT_THROW(loadMeshFile("/nonexistent/mesh.dae"), Error);
  // A FIFO (or a folder) in place of a mesh is refused, never read (it would block forever).
  const auto dir = test::scratchDir();
  ASSERT_EQ(::mkfifo((dir / "fifo.dae").c_str(), 0600), 0);
  try {
    loadMeshFile(dir / "fifo.dae");
    ADD_FAILURE() << "a FIFO was read as a mesh";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  fs::create_directory(dir / "folder.obj");
  EXPECT_THROW(loadMeshFile(dir / "folder.obj"), Error);
}

// assimp 5.2's COLLADA importer dereferences null on this file (a <float_array> with no count
// and a scene url naming nothing; found by fuzz_mesh): the mesh is read in a child process, so
// the crash is one message naming the file, and the next mesh still loads.
TEST(Mesh, AnImporterCrashIsOneMessageNamingTheFile) {
  const auto dir = test::scratchDir();
  std::ifstream in(test::sourceDir() / "tests/fuzz/regressions/mesh/dae_no_float_array_count_segv",
                   std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1u);
  {
    std::ofstream out(dir / "crash.dae", std::ios::binary);
    out << bytes.substr(1);  // byte 0 is the fuzz target's choice of extension
  }
  try {
    loadMeshFile(dir / "crash.dae");
    ADD_FAILURE() << "the malformed COLLADA file loaded";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "crash.dae").string()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_EQ(loadMeshFile(test::sourceDir() / "tests/data/cube.obj").triangles.size(), 12u);
}

// A <p> index list with a stray byte in it (found by fuzz_mesh): assimp sized an array by the
// number it made of it and asked for 1.6 GB. The indices are checked before assimp reads the
// file, against the count of the file's values.
TEST(Mesh, ADamagedColladaIndexIsRefusedBeforeTheImporterAllocates) {
  const auto dir = test::scratchDir();
  std::ifstream in(test::sourceDir() / "tests/fuzz/regressions/mesh/dae_garbage_index_oom",
                   std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1u);
  std::string dae = bytes.substr(1);  // byte 0 is the fuzz target's choice of extension
  std::ofstream(dir / "garbage.dae", std::ios::binary) << dae;
  try {
    loadMeshFile(dir / "garbage.dae");
    ADD_FAILURE() << "the damaged COLLADA file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a <p> holds"), std::string::npos) << e.what();
  }
  // The same index too large, in digits: refused; the file with its bytes fixed: loads.
  const size_t p = dae.find("<p>0") + 4, end = dae.find(' ', p);
  std::ofstream(dir / "huge.dae", std::ios::binary)
      << dae.substr(0, p) << "99999999" << dae.substr(end);
  EXPECT_THROW(loadMeshFile(dir / "huge.dae"), Error);
  std::ofstream(dir / "fixed.dae", std::ios::binary) << dae.substr(0, p) << " 1" << dae.substr(end);
  EXPECT_GT(loadMeshFile(dir / "fixed.dae").triangles.size(), 0u);
}

TEST(Mesh, ColladaInchUnitsAndInstanceNodes) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // cafe_table.dae: inch units and <instance_node>; 0.913 m square top at 0.775 m.
  const Aabb t =
      loadMeshFile(test::sharedData() / "env_cafe/models/cafe_table/meshes/cafe_table.dae")
          .triangleBounds();
  EXPECT_NEAR(t.max.z(), 0.775, 0.005);
  EXPECT_NEAR(t.max.x() - t.min.x(), 0.913, 0.01);
  EXPECT_NEAR(t.max.y() - t.min.y(), 0.913, 0.01);
  EXPECT_NEAR(t.min.z(), 0.0, 0.01);  // Z up kept: the up-axis is ignored
}

TEST(Mesh, StrayVerticesDoNotEnterBounds) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // cafe.dae holds two unreferenced vertices at (26.99, 13.28, 11.75) m.
  const Aabb b =
      loadMeshFile(test::sharedData() / "env_cafe/models/cafe/meshes/cafe.dae").triangleBounds();
  EXPECT_NEAR(b.max.x(), 5.09, 0.02);
  EXPECT_NEAR(b.min.y(), -12.20, 0.02);
  EXPECT_NEAR(b.max.z(), 2.87, 0.02);
}

TEST(Mesh, ColladaMillimetreUnits) {
  VANTAGE_REQUIRE_SHARED_DATA();
  // coke_can.dae: unit 0.001; a 6.7 cm wide, 12.4 cm tall can (its SDF visual pose shifts z).
  const Aabb b = loadMeshFile(test::sharedData() / "objects/gazebo/coke_can/meshes/coke_can.dae")
                     .triangleBounds();
  EXPECT_NEAR(b.max.z() - b.min.z(), 0.124, 0.005);
  EXPECT_NEAR(b.max.x() - b.min.x(), 0.067, 0.005);
}

}  // namespace
}  // namespace vantage
