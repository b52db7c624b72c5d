// Gazebo worlds as people ship them: each convention of URI resolution, gz-sim poses and frames,
// Fuel URIs and broken models, in a small world this test writes (no third-party file needed),
// checked against hand-computed positions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/memory.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/world.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::ScopedEnv;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  test::writeText(p, text);
}

/// A unit cube mesh (base at z = 0) as OBJ, at `p`.
void writeCube(const fs::path& p) {
  fs::create_directories(p.parent_path());
  fs::copy_file(test::sourceDir() / "tests/data/cube.obj", p, fs::copy_options::overwrite_existing);
}

/// A Gazebo model folder NAME under `root`: model.config, model.sdf with one mesh visual.
void writeModel(const fs::path& root, const std::string& name, const std::string& mesh_uri) {
  write(root / name / "model.config", "<?xml version='1.0'?><model><name>" + name +
                                          "</name><sdf version='1.6'>model.sdf</sdf></model>");
  write(root / name / "model.sdf",
        "<?xml version='1.0'?><sdf version='1.6'><model name='" + name +
            "'><static>true</static><link name='link'><visual name='v'><geometry><mesh><uri>" +
            mesh_uri + "</uri></mesh></geometry></visual></link></model></sdf>");
}

std::string world(const std::string& body, const char* version = "1.9") {
  return std::string("<?xml version='1.0'?><sdf version='") + version + "'><world name='w'>" +
         body + "</world></sdf>";
}

const WorldObject& object(const World& w, const std::string& name) {
  for (const auto& o : w.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

Eigen::Vector3d centre(const WorldObject& o) { return (o.bounds.min + o.bounds.max) / 2; }

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string allWarnings(const World& w) {
  std::string s;
  for (const auto& x : w.warnings) s += x + "\n";
  return s;
}

TEST(SdfConventions, ModelUrisOnEveryModelRoot) {
  const auto dir = test::scratchDir();
  // gz-sim: GZ_SIM_RESOURCE_PATH; classic: GAZEBO_MODEL_PATH; a package's ../models.
  writeModel(dir / "gz_models", "gz_cube", "model://gz_cube/meshes/cube.obj");
  writeCube(dir / "gz_models/gz_cube/meshes/cube.obj");
  writeModel(dir / "classic_models", "classic_cube", "meshes/cube.obj");  // bare, model-relative
  writeCube(dir / "classic_models/classic_cube/meshes/cube.obj");
  writeModel(dir / "pkg/models", "pkg_cube", "model://pkg_cube/meshes/cube.obj");
  writeCube(dir / "pkg/models/pkg_cube/meshes/cube.obj");
  write(dir / "pkg/worlds/w.world",
        world("<include><uri>model://gz_cube</uri><pose>1 0 0 0 0 0</pose></include>"
              "<include><uri>model://classic_cube</uri><pose>0 2 0 0 0 0</pose></include>"
              "<include><uri>model://pkg_cube</uri><name>mine</name><pose>0 0 3 0 0 0</pose>"
              "<static>true</static></include>"));
  const ScopedEnv gz("GZ_SIM_RESOURCE_PATH", (dir / "gz_models").string());
  const ScopedEnv classic("GAZEBO_MODEL_PATH", (dir / "classic_models").string());
  const World w = loadWorld(dir / "pkg/worlds/w.world");
  ASSERT_EQ(w.objects.size(), 3u) << allWarnings(w);
  EXPECT_TRUE(centre(object(w, "gz_cube")).isApprox(Eigen::Vector3d(1, 0, 0.5), 1e-5));
  EXPECT_TRUE(centre(object(w, "classic_cube")).isApprox(Eigen::Vector3d(0, 2, 0.5), 1e-5));
  EXPECT_TRUE(centre(object(w, "mine")).isApprox(Eigen::Vector3d(0, 0, 3.5), 1e-5));
  EXPECT_TRUE(w.skipped.empty());
}

TEST(SdfConventions, FileUrisRelativeToThePackageRootAndAbsolute) {
  const auto dir = test::scratchDir();
  writeCube(dir / "pkg/models/table/meshes/t.obj");
  writeCube(dir / "abs/cube.obj");
  writeCube(dir / "res/shared/cube.obj");
  const std::string link = "<link name='l'><visual name='v'><geometry><mesh><uri>";
  const std::string end = "</uri></mesh></geometry></visual></link></model>";
  write(
      dir / "pkg/worlds/w.world",
      world("<model name='a'><pose>1 1 0 0 0 0</pose>" + link + "file://models/table/meshes/t.obj" +
            end + "<model name='b'><pose>2 2 0 0 0 0</pose>" + link + "file://" +
            (dir / "abs/cube.obj").string() + end + "<model name='c'><pose>3 3 0 0 0 0</pose>" +
            link + "shared/cube.obj" + end));
  const ScopedEnv res("GAZEBO_RESOURCE_PATH", (dir / "res").string());
  const World w = loadWorld(dir / "pkg/worlds/w.world");
  ASSERT_EQ(w.objects.size(), 3u) << allWarnings(w);
  EXPECT_TRUE(centre(object(w, "a")).isApprox(Eigen::Vector3d(1, 1, 0.5), 1e-5));
  EXPECT_TRUE(centre(object(w, "b")).isApprox(Eigen::Vector3d(2, 2, 0.5), 1e-5));
  EXPECT_TRUE(centre(object(w, "c")).isApprox(Eigen::Vector3d(3, 3, 0.5), 1e-5));
}

TEST(SdfConventions, UnresolvableUriNamesEveryRootAndTheWorldStillMaps) {
  const auto dir = test::scratchDir();
  const std::string box =
      "<model name='box'><link name='l'><visual name='v'><geometry><box><size>1 1 1</size></box>"
      "</geometry></visual></link></model>";
  write(dir / "pkg/worlds/w.world", world(box + "\n<include><uri>model://nowhere</uri></include>"));
  const ScopedEnv gz("GZ_SIM_RESOURCE_PATH", (dir / "gz").string());
  SdfOptions o;
  o.model_path = {dir / "mine"};
  const World w = loadWorld(dir / "pkg/worlds/w.world", o);
  ASSERT_EQ(w.objects.size(), 1u);
  ASSERT_EQ(w.skipped.size(), 1u);
  const std::string why = w.skipped[0].reason;
  for (const fs::path& root :
       {dir / "mine", dir / "gz", dir / "pkg/models", dir / "pkg/worlds/models"})
    EXPECT_TRUE(contains(why, root.string())) << why;
  EXPECT_TRUE(contains(w.skipped[0].where, "w.world:2")) << w.skipped[0].where;
  EXPECT_TRUE(contains(allWarnings(w), "'model://nowhere' skipped")) << allWarnings(w);
  // --strict: the same problem is an error, naming the file and line.
  o.strict = true;
  try {
    loadWorld(dir / "pkg/worlds/w.world", o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "w.world:2")) << e.what();
    EXPECT_TRUE(contains(e.what(), "strict")) << e.what();
  }
}

TEST(SdfConventions, AWorldWhoseEveryModelIsSkippedIsRefused) {
  const auto dir = test::scratchDir();
  write(dir / "w.world",
        world("<include><uri>https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane</uri>"
              "</include><include><uri>model://nowhere</uri></include>"
              "<include><uri>model://gone</uri></include>"));
  try {
    loadWorld(dir / "w.world");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "every model of the world was skipped (2)")) << e.what();
    EXPECT_TRUE(contains(e.what(), "model://nowhere")) << e.what();
  }
}

TEST(SdfConventions, FuelUris) {
  const auto dir = test::scratchDir();
  const std::string fuel = "https://fuel.gazebosim.org/1.0/OpenRobotics/models/";
  write(dir / "w.sdf", world("<include><uri>" + fuel +
                             "Ground Plane</uri><pose>0 0 0.1 0 0 0</pose></include>"
                             "<include><uri>" +
                             fuel +
                             "Sun</uri></include>"
                             "<include><uri>" +
                             fuel +
                             "Cafe%20table</uri><pose>2 0 0 0 0 0</pose></include>"
                             "<include><uri>" +
                             fuel + "Coke Can/3</uri><pose>5 0 0 0 0 0</pose></include>"));
  // Cafe table is in the local Fuel cache (two versions: the newest is taken); the can is not.
  const fs::path cache = dir / "cache/fuel.gazebosim.org/openrobotics/models/cafe table";
  writeModel(cache / "1", "old", "meshes/nothing.obj");
  write(cache / "2/model.sdf",
        "<sdf version='1.9'><model name='cafe_table'><link name='l'><visual name='v'><geometry>"
        "<mesh><uri>" +
            fuel +
            "Cafe table/2/files/meshes/table.obj</uri></mesh></geometry>"
            "</visual></link></model></sdf>");
  writeCube(cache / "2/meshes/table.obj");
  const ScopedEnv env("GZ_FUEL_CACHE_PATH", (dir / "cache").string());
  const World w = loadWorld(dir / "w.sdf");
  ASSERT_EQ(w.planes.size(), 1u);  // the ground plane, built in
  EXPECT_DOUBLE_EQ(w.planes[0].z_m, 0.1);
  ASSERT_EQ(w.objects.size(), 1u) << allWarnings(w);  // the sun is a light
  EXPECT_TRUE(centre(w.objects[0]).isApprox(Eigen::Vector3d(2, 0, 0.5), 1e-5));
  ASSERT_EQ(w.skipped.size(), 1u);
  EXPECT_TRUE(contains(w.skipped[0].reason, "is a Fuel model, not available offline"))
      << w.skipped[0].reason;
  EXPECT_TRUE(contains(w.skipped[0].reason, "gz fuel download")) << w.skipped[0].reason;
  EXPECT_TRUE(contains(w.skipped[0].reason, "GZ_SIM_RESOURCE_PATH")) << w.skipped[0].reason;
}

TEST(SdfConventions, PosesRelativeToFramesQuaternionsAndDegrees) {
  const auto dir = test::scratchDir();
  const std::string cube = "<geometry><box><size>0.2 0.2 0.2</size></box></geometry>";
  write(dir / "w.sdf",
        world(
            // A model at (1, 0, 0) turned 90° about z, in degrees.
            "<model name='base'><pose degrees='true'>1 0 0 0 0 90</pose>"
            "<link name='l'><visual name='v'>" +
            cube +
            "</visual></link></model>"
            // Relative to it: 1 m along base's x, which is the world's y.
            "<model name='next'><pose relative_to='base'>1 0 0 0 0 0</pose>"
            "<link name='l'><visual name='v'>" +
            cube +
            "</visual></link></model>"
            // A <frame> of the world, and a model relative to it.
            "<frame name='corner'><pose>10 10 0 0 0 0</pose></frame>"
            "<model name='at_corner'><pose relative_to='corner'>0 0 1 0 0 0</pose>"
            "<link name='l'><visual name='v'>" +
            cube +
            "</visual></link></model>"
            // Inside a model: a frame attached to a link, a link posed relative to the frame, a
            // quaternion (90° about z: qz = qw = √½).
            "<model name='robot'><pose rotation_format='quat_xyzw'>0 5 0 0 0 0.7071067811865476 "
            "0.7071067811865476</pose>"
            "<link name='base_link'><pose>1 0 0 0 0 0</pose></link>"
            "<frame name='mount' attached_to='base_link'><pose>0 0 2 0 0 0</pose></frame>"
            "<link name='head'><pose relative_to='mount'>0.5 0 0 0 0 0</pose>"
            "<visual name='v'>" +
            cube + "</visual></link></model>"));
  const World w = loadWorld(dir / "w.sdf");
  ASSERT_EQ(w.objects.size(), 4u) << allWarnings(w);
  EXPECT_TRUE(centre(object(w, "base")).isApprox(Eigen::Vector3d(1, 0, 0), 1e-6));
  EXPECT_LT((centre(object(w, "next")) - Eigen::Vector3d(1, 1, 0)).norm(), 1e-6);
  EXPECT_LT((centre(object(w, "at_corner")) - Eigen::Vector3d(10, 10, 1)).norm(), 1e-6);
  // head: mount = base_link (1,0,0) + (0,0,2); head = mount + (0.5,0,0) = (1.5, 0, 2) in the
  // robot frame; the robot turned 90° at (0, 5, 0) puts it at (0, 6.5, 2).
  EXPECT_LT((centre(object(w, "robot")) - Eigen::Vector3d(0, 6.5, 2)).norm(), 1e-6);
}

TEST(SdfConventions, FramesInsideNestedModelsByScopedName) {
  const auto dir = test::scratchDir();
  const std::string cube = "<geometry><box><size>0.2 0.2 0.2</size></box></geometry>";
  write(dir / "w.sdf",
        world("<model name='cart'><pose>1 2 0 0 0 0</pose>"
              "<model name='shelf'><pose>0.5 0 0 0 0 0</pose>"
              "<link name='board'><pose>0 0 0.8 0 0 0</pose></link></model>"
              // A link of the cart posed on the nested shelf's board: (1.5, 2, 0.8) + 0.1 up.
              "<link name='box'><pose relative_to='shelf::board'>0 0 0.1 0 0 0</pose>"
              "<visual name='v'>" +
              cube + "</visual></link></model>"));
  const World w = loadWorld(dir / "w.sdf");
  ASSERT_EQ(w.objects.size(), 1u) << allWarnings(w);
  EXPECT_LT((centre(w.objects[0]) - Eigen::Vector3d(1.5, 2, 0.9)).norm(), 1e-6);
  write(dir / "bad.sdf",
        world("<model name='cart'><model name='shelf'><link name='board'/></model>"
              "<link name='box'><pose relative_to='shelf::nothing'/><visual name='v'>" +
              cube + "</visual></link></model>"));
  try {
    loadWorld(dir / "bad.sdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "no frame 'nothing' in model 'cart::shelf'")) << e.what();
  }
}

TEST(SdfConventions, BadFramesAreClearErrors) {
  const auto dir = test::scratchDir();
  const std::string cube = "<geometry><box><size>1 1 1</size></box></geometry>";
  write(dir / "unknown.sdf",
        world("<model name='m'><pose relative_to='nowhere'>0 0 0 0 0 0</pose><link name='l'>"
              "<visual name='v'>" +
              cube + "</visual></link></model>"));
  try {
    loadWorld(dir / "unknown.sdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "no frame 'nowhere' in the world")) << e.what();
  }
  write(dir / "cycle.sdf",
        world("<frame name='a'><pose relative_to='b'>1 0 0 0 0 0</pose></frame>"
              "<frame name='b'><pose relative_to='a'>1 0 0 0 0 0</pose></frame>"
              "<model name='m'><pose relative_to='a'/><link name='l'><visual name='v'>" +
              cube + "</visual></link></model>"));
  try {
    loadWorld(dir / "cycle.sdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "cycle")) << e.what();
  }
}

TEST(SdfConventions, NestedModelsAndIncludesInsideModels) {
  const auto dir = test::scratchDir();
  writeModel(dir / "models", "leg", "meshes/cube.obj");
  writeCube(dir / "models/leg/meshes/cube.obj");
  write(dir / "worlds/w.world",
        world("<model name='desk'><pose>2 0 0 0 0 0</pose>"
              "<model name='top'><pose>0 0 1 0 0 0</pose><link name='l'><visual name='v'>"
              "<geometry><box><size>1 1 0.1</size></box></geometry></visual></link></model>"
              "<include><uri>model://leg</uri><name>leg1</name><pose>0.4 0 0 0 0 0</pose></include>"
              "</model>"));
  const World w = loadWorld(dir / "worlds/w.world");
  ASSERT_EQ(w.objects.size(), 2u) << allWarnings(w);
  EXPECT_TRUE(centre(object(w, "desk::top")).isApprox(Eigen::Vector3d(2, 0, 1), 1e-6));
  EXPECT_TRUE(centre(object(w, "desk::leg1")).isApprox(Eigen::Vector3d(2.4, 0, 0.5), 1e-5));
}

TEST(SdfConventions, BrokenMeshesAreSkippedOrMatchedIgnoringCase) {
  const auto dir = test::scratchDir();
  writeModel(dir / "models", "chair", "meshes/Chair.OBJ");  // the file is meshes/chair.obj
  writeCube(dir / "models/chair/meshes/chair.obj");
  writeModel(dir / "models", "lamp", "meshes/lamp.dae");  // no such file
  write(dir / "worlds/w.world",
        world("<include><uri>model://chair</uri></include><include><uri>model://lamp</uri>"
              "<pose>3 0 0 0 0 0</pose></include>"));
  const World w = loadWorld(dir / "worlds/w.world");
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].name, "chair");
  const std::string warnings = allWarnings(w);
  EXPECT_TRUE(contains(warnings, "only when letter case is ignored")) << warnings;
  ASSERT_EQ(w.skipped.size(), 1u);
  EXPECT_EQ(w.skipped[0].name, "lamp");
  // The file that names the mesh, with its line.
  EXPECT_TRUE(contains(w.skipped[0].where, (dir / "models/lamp/model.sdf").string() + ":"))
      << w.skipped[0].where;
  SdfOptions strict;
  strict.strict = true;
  EXPECT_THROW(loadWorld(dir / "worlds/w.world", strict), Error);
}

TEST(SdfConventions, AnExactMatchOnALaterRootWinsOverACaseMatchOnAnEarlierOne) {
  const auto dir = test::scratchDir();
  writeModel(dir / "first", "Desk", "meshes/cube.obj");  // model://desk only up to case
  writeCube(dir / "first/Desk/meshes/cube.obj");
  writeModel(dir / "second", "desk", "meshes/cube.obj");
  writeCube(dir / "second/desk/meshes/cube.obj");
  write(dir / "w.world", world("<include><uri>model://desk</uri></include>"));
  SdfOptions o;
  o.model_path = {dir / "first", dir / "second"};
  const World w = loadWorld(dir / "w.world", o);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_FALSE(contains(allWarnings(w), "letter case")) << allWarnings(w);
  bool from_second = false;
  for (const auto& f : w.input_files) from_second |= contains(f.string(), "second/desk/model.sdf");
  EXPECT_TRUE(from_second);
}

TEST(SdfConventions, AModelWithInvalidXmlIsSkippedLikeAnyBrokenModel) {
  const auto dir = test::scratchDir();
  write(dir / "models/broken/model.sdf", "<sdf><model name='broken'><link>");
  write(dir / "worlds/w.world",
        world("<include><uri>model://broken</uri></include><model name='box'><link name='l'>"
              "<visual name='v'><geometry><box><size>1 1 1</size></box></geometry></visual>"
              "</link></model>"));
  const World w = loadWorld(dir / "worlds/w.world");
  ASSERT_EQ(w.objects.size(), 1u);
  ASSERT_EQ(w.skipped.size(), 1u);
  EXPECT_TRUE(contains(w.skipped[0].reason, "invalid XML")) << w.skipped[0].reason;
}

TEST(SdfConventions, RecursiveIncludesAndUrdfModels) {
  const auto dir = test::scratchDir();
  write(dir / "models/a/model.sdf",
        "<sdf version='1.6'><model name='a'><include><uri>model://b</uri></include></model></sdf>");
  write(dir / "models/b/model.sdf",
        "<sdf version='1.6'><model name='b'><include><uri>model://a</uri></include></model></sdf>");
  write(dir / "worlds/loop.world", world("<include><uri>model://a</uri></include>"));
  try {
    loadWorld(dir / "worlds/loop.world");
    FAIL();
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "recursive (model.sdf")) << e.what();
  }
  write(dir / "models/arm/model.config",
        "<model><name>arm</name><sdf version='1.6'>model.urdf</sdf></model>");
  write(dir / "models/arm/model.urdf", "<robot name='arm'/>");
  write(dir / "worlds/urdf.world",
        world("<include><uri>model://arm</uri></include><model name='box'><link name='l'>"
              "<visual name='v'><geometry><box><size>1 1 1</size></box></geometry></visual></link>"
              "</model>"));
  const World w = loadWorld(dir / "worlds/urdf.world");
  ASSERT_EQ(w.skipped.size(), 1u);
  EXPECT_TRUE(contains(w.skipped[0].reason, "URDF-in-SDF is out of scope")) << w.skipped[0].reason;
}

TEST(SdfConventions, GeometryWithoutItsSizeIsAnError) {
  const auto dir = test::scratchDir();
  for (const std::string g :
       {"<box/>", "<cylinder><length>1</length></cylinder>", "<sphere/>",
        "<box><size>1 0 1</size></box>", "<sphere><radius>0</radius></sphere>",
        "<box><size>1 nan 1</size></box>"}) {
    write(dir / "w.sdf", world("<model name='m'><link name='l'><visual name='v'><geometry>" + g +
                               "</geometry></visual></link></model>"));
    try {
      loadWorld(dir / "w.sdf");
      ADD_FAILURE() << g << " was accepted";
    } catch (const Error& e) {
      EXPECT_TRUE(contains(e.what(), "w.sdf:1")) << e.what();
    }
  }
}

TEST(SdfConventions, FarOutliersAreSkippedNotMapped) {
  const auto dir = test::scratchDir();
  auto box = [](const std::string& name, const std::string& pose) {
    return "<model name='" + name + "'><pose>" + pose +
           "</pose><link name='l'><visual name='v'><geometry><box><size>1 1 1</size></box>"
           "</geometry></visual></link></model>";
  };
  write(dir / "w.sdf", world(box("floor", "0 0 -0.5 0 0 0") + box("table", "1 1 0.5 0 0 0") +
                             box("lost", "0 0 343000 0 0 0") + box("far", "-2e6 0 0 0 0 0")));
  const World w = loadWorld(dir / "w.sdf");
  ASSERT_EQ(w.objects.size(), 2u);
  ASSERT_EQ(w.skipped.size(), 2u);
  EXPECT_TRUE(contains(w.skipped[0].reason + w.skipped[1].reason, "more than 100 m"));
  const Aabb b = w.bounds();
  EXPECT_LT(b.max.z(), 2.0);
  EXPECT_GT(b.min.x(), -1.0);
  // Explicit bounds: only what lies inside.
  SdfOptions o;
  Aabb region;
  region.min = Eigen::Vector3d(0.6, 0.6, -1);  // the floor box ends at 0.5
  region.max = Eigen::Vector3d(5, 5, 5);
  o.bounds = region;
  const World inside = loadWorld(dir / "w.sdf", o);
  ASSERT_EQ(inside.objects.size(), 1u);
  EXPECT_EQ(inside.objects[0].name, "table");
  region.min = Eigen::Vector3d(100, 100, 100);
  region.max = Eigen::Vector3d(101, 101, 101);
  o.bounds = region;
  EXPECT_THROW(loadWorld(dir / "w.sdf", o), Error);
}

TEST(SdfConventions, AHugeWorldIsRefusedBeforeAllocating) {
  const auto dir = test::scratchDir();
  const auto floor = [&](double side_m) {
    std::ostringstream size;
    size << side_m << " " << side_m << " 0.1";
    write(dir / "w.sdf", world("<model name='floor'><link name='l'><visual name='v'><geometry><box>"
                               "<size>" +
                               size.str() + "</size></box></geometry></visual></link></model>"));
    return loadWorld(dir / "w.sdf");
  };
  const auto refusal = [](const World& w) {
    try {
      gridForWorld(w, 0.05, 0.1);
    } catch (const Error& e) {
      EXPECT_TRUE(contains(e.what(), "resolution_m")) << e.what();  // the fix
      return std::string(e.what());
    }
    return std::string();
  };
  // 10 km: wider than any building, refused by its extent.
  std::string why = refusal(floor(10000));
  EXPECT_TRUE(contains(why, "the map's grid (2e+05 x 2e+05")) << why;
  EXPECT_TRUE(contains(why, "wider than the 1000 m")) << why;
  // 900 m at 5 cm: 2.9 G voxels, more than one map may hold.
  why = refusal(floor(900));
  EXPECT_TRUE(contains(why, "more than the 2000 M voxels")) << why;
  // 400 m: 0.6 G voxels, 1.1 GiB, refused against the memory limit given.
  setMemoryLimitBytes(256u << 20);
  why = refusal(floor(400));
  setMemoryLimitBytes(0);
  EXPECT_TRUE(contains(why, "needs 1.1 GiB, more than the 256.0 MiB")) << why;
}

}  // namespace
}  // namespace vantage
