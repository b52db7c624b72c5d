// Fuzz target robot_profile: loadRobotProfile (vantage/runtime/robot_profile.h) on the input as a
// robot profile file (maps/robots/*.yaml), then what map, bake and plan do with one: record()
// and config::applyRobotProfile.
#include "fuzz_support.h"
#include "vantage/config/config.h"
#include "vantage/runtime/robot_profile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("robot_profile") / "robot.yaml";
  fuzz::writeFile(path, data, size);
  fuzz::contract("loadRobotProfile", [&] {
    const RobotProfile r = loadRobotProfile(path.string());
    // As MAP.bt.json is written.
    (void)config::toJson(r).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    BakeOptions bake;
    MapOptions map;
    config::applyRobotProfile(r, &bake);
    config::applyRobotProfile(r, &map);
  });
  return 0;
}
