// Fuzz target robot_profile: cli::loadRobotProfile (tools/commands.h) on the input as a robot
// profile file (maps/robots/*.yaml), then what map, bake and plan do with one: record() and
// applyTo().
#include "commands.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  const auto path = fuzz::scratchDir("robot_profile") / "robot.yaml";
  fuzz::writeFile(path, data, size);
  fuzz::contract("loadRobotProfile", [&] {
    const cli::RobotProfile r = cli::loadRobotProfile(path.string());
    (void)r.record().dump(-1, ' ', false,
                          nlohmann::json::error_handler_t::replace);  // as MAP.bt.json is written
    BakeOptions bake;
    MapOptions map;
    r.applyTo(&bake);
    r.applyTo(&map);
  });
  return 0;
}
