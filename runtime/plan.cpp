#include "vantage/runtime/plan.h"

#include <nlohmann/json.hpp>

#include "vantage/core/error.h"

namespace vantage {

Plan planNextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
                  const RobotOptions& r, const DecideOptions& d) {
  // viewpoint_time stops its travel times once nothing farther can win (the same decision).
  TravelTimes tt;
  Plan p;
  p.policy = policy;
  if (policy == Policy::kViewpointTime) {
    p.decision = decideNearestFirst(b, s, robot, r, d, &tt);
  } else {
    tt = travelTimes(b, robot);
    p.decision = decide(b, s, tt, robot, policy, r, d);
  }
  p.explored_m2 = s.prevAreaM2();
  p.total_m2 = s.totalAreaM2();
  if (p.done()) {
    if (s.exploredCount() < b.cells() &&
        p.decision.why_none.find("no viewpoint is reachable") != std::string::npos)
      throw Error(b.dir.string() + ": " + p.decision.why_none + " at pose " +
                  std::to_string(robot.x_m) + "," + std::to_string(robot.y_m) + "," +
                  std::to_string(robot.yaw_rad));
    return p;
  }
  const int64_t position = p.decision.viewpoint / b.orientations;
  p.view = {b.positions[static_cast<size_t>(position)][0],
            b.positions[static_cast<size_t>(position)][1],
            b.yaw_rad[static_cast<size_t>(p.decision.viewpoint % b.orientations)]};
  for (int32_t c : tt.path(b.cell_of_position[static_cast<size_t>(position)]))
    p.path_m.push_back({b.origin_x_m + (c % b.grid_width + 0.5) * b.stride_m,
                        b.origin_y_m + (c / b.grid_width + 0.5) * b.stride_m});
  return p;
}

std::string planJson(const Plan& p) {
  nlohmann::json j = {
      {"policy", policyName(p.policy)}, {"explored_m2", p.explored_m2}, {"total_m2", p.total_m2}};
  if (p.done()) {
    j["viewpoint"] = nullptr;  // the search is over: nothing reachable adds area
    j["reason"] = p.decision.why_none;
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  // Positions are float32 in the bundle: print them as the floats they are.
  j["viewpoint"] = {{"index", p.decision.viewpoint},
                    {"x_m", static_cast<float>(p.view.x_m)},
                    {"y_m", static_cast<float>(p.view.y_m)},
                    {"yaw_rad", p.view.yaw_rad}};
  j["score"] = p.decision.score;
  j["new_area_m2"] = p.decision.new_area_m2;
  j["time_s"] = p.decision.time_s;
  j["path_length_m"] = p.decision.path_m;
  nlohmann::json path = nlohmann::json::array();
  for (const auto& xy : p.path_m) path.push_back({xy[0], xy[1]});
  j["path_m"] = path;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace vantage
