// The scene format: pose composition, templates, walls, scale, and strict error messages.
#include <gtest/gtest.h>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/world.h"

namespace vantage {
namespace {

const WorldObject& byName(const World& w, const std::string& name) {
  for (const auto& o : w.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

std::string errorOf(const std::string& yaml) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "w.yaml", yaml);
  try {
    loadWorld(dir / "w.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = "vantage_world: 1\nname: t\nobjects:\n";

TEST(SceneYaml, TemplatePartsComposeParentThenChild) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "w.yaml", R"(vantage_world: 1
name: t
templates:
  bar:
    class: table
    parts:
      - {box: {size: [0.2, 0.1, 0.1]}, pose: [1.0, 0, 0.5, 0, 0, 0]}
objects:
  - {name: b, template: bar, pose: [5, 0, 0, 0, 0, 1.5707963267948966]}
  - {name: s, class: shelf, box: {size: [1, 1, 1]}, scale: [2, 1, 0.5], pose: [0, 0, 1, 0, 0, 0]}
start_poses:
  A: [1, 2, 0.5]
)");
  const World w = loadWorld(dir / "w.yaml");
  // The part sits 1 m along the template's x, which the instance turns to +y: centre (5, 1, 0.5).
  const Aabb& b = byName(w, "b").bounds;
  EXPECT_NEAR((b.min.x() + b.max.x()) / 2, 5.0, 1e-5);
  EXPECT_NEAR((b.min.y() + b.max.y()) / 2, 1.0, 1e-5);
  EXPECT_NEAR(b.max.x() - b.min.x(), 0.1, 1e-5);  // 0.2 along x became along y
  EXPECT_NEAR(b.max.y() - b.min.y(), 0.2, 1e-5);
  EXPECT_EQ(byName(w, "b").cls, "table");
  // Scale acts in the element's frame before its pose.
  const Aabb& s = byName(w, "s").bounds;
  EXPECT_NEAR(s.max.x() - s.min.x(), 2.0, 1e-6);
  EXPECT_NEAR(s.max.z() - s.min.z(), 0.5, 1e-6);
  EXPECT_NEAR(s.min.z(), 0.75, 1e-6);
  ASSERT_EQ(w.start_poses.count("A"), 1u);
  EXPECT_DOUBLE_EQ(w.start_poses.at("A").yaw_rad, 0.5);
}

TEST(SceneYaml, WallsStandOnTheFloorAndCloseCorners) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "w.yaml", std::string(kHeader) +
                                      "  - {name: w, class: wall, wall: {from: [0, 0], to: [0, 4], "
                                      "thickness: 0.2, height: 2.5}}\n");
  const Aabb b = byName(loadWorld(dir / "w.yaml"), "w").bounds;  // a copy: the World is a temporary
  EXPECT_NEAR(b.min.z(), 0.0, 1e-6);
  EXPECT_NEAR(b.max.z(), 2.5, 1e-6);
  EXPECT_NEAR(b.min.y(), -0.1, 1e-6);  // extends thickness/2 past each end
  EXPECT_NEAR(b.max.y(), 4.1, 1e-6);
  EXPECT_NEAR(b.max.x() - b.min.x(), 0.2, 1e-6);
}

TEST(SceneYaml, MeshElementsLoadRelativeToTheWorldFile) {
  const World w = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  EXPECT_EQ(w.name, "test_room");
  const auto dir = test::scratchDir();
  std::filesystem::copy_file(test::sourceDir() / "tests/data/cube.obj", dir / "cube.obj");
  test::writeText(dir / "w.yaml",
                  std::string(kHeader) +
                      "  - {name: c, class: 'object:cube', mesh: {path: cube.obj}, scale: 0.1}\n");
  const Aabb b = byName(loadWorld(dir / "w.yaml"), "c").bounds;  // a copy: the World is a temporary
  EXPECT_NEAR(b.max.z(), 0.1, 1e-6);
  EXPECT_NEAR(b.max.x() - b.min.x(), 0.1, 1e-6);
}

TEST(SceneYaml, ErrorsNameFileLineAndKey) {
  std::string e =
      errorOf(std::string(kHeader) + "  - {class: table, box: {size: [1, 1, 1]}, colour: red}\n");
  EXPECT_NE(e.find("w.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) + "  - {class: table, box: {size: [1, wide, 1]}}\n");
  EXPECT_NE(e.find("must be a number, not 'wide'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) + "  - {class: tabel, box: {size: [1, 1, 1]}}\n");
  EXPECT_NE(e.find("unknown class 'tabel'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) +
              "  - {class: table, box: {size: [1, 1, 1]}, sphere: {radius: 1}}\n");
  EXPECT_NE(e.find("exactly one of"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) +
              "  - {class: table, box: {size: [1, 1, 1]}, pose: [1, 2, 3]}\n");
  EXPECT_NE(e.find("pose must be a list of 6 numbers"), std::string::npos) << e;

  e = errorOf("vantage_world: 2\nname: t\nobjects: []\n");
  EXPECT_NE(e.find("unsupported vantage_world version 2"), std::string::npos) << e;
  e = errorOf("vantage_world: 1.5\nname: t\nobjects: []\n");  // not read as 1 (issue 14)
  EXPECT_NE(e.find("unsupported vantage_world version 1.5"), std::string::npos) << e;

  e = errorOf("name: t\nobjects: []\n");
  EXPECT_NE(e.find("missing the required key 'vantage_world'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) + "  - {class: table, template: nothing}\n");
  EXPECT_NE(e.find("unknown template 'nothing'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) +
              "  - {name: a, class: table, box: {size: [1, 1, 1]}}\n"
              "  - {name: a, class: table, box: {size: [1, 1, 1]}}\n");
  EXPECT_NE(e.find("duplicate element name 'a'"), std::string::npos) << e;

  e = errorOf(std::string(kHeader) + "  - {class: table, box: {size: [1, 1, 1]}\n");
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
}

TEST(SceneYaml, MissingFileAndBrokenMesh) {
  try {
    loadWorld("/nonexistent/world.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
  const auto dir = test::scratchDir();
  std::filesystem::copy_file(test::sourceDir() / "tests/data/broken.obj", dir / "broken.obj");
  test::writeText(dir / "w.yaml", std::string(kHeader) +
                                      "  - {name: m, class: clutter, mesh: {path: broken.obj}}\n");
  try {
    loadWorld(dir / "w.yaml");
    FAIL() << "a broken mesh must not load";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("w.yaml:4"), std::string::npos) << m;
    EXPECT_NE(m.find("broken.obj"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace vantage
