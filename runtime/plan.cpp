#include "vantage/runtime/plan.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

Plan nextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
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
  fillPath(b, tt, &p);
  return p;
}

void fillPath(const Bundle& b, const TravelTimes& tt, Plan* p) {
  if (p->done()) return;
  p->view = b.viewPose(p->decision.viewpoint);
  const int64_t position = b.positionOf(p->decision.viewpoint);
  p->path_cells = tt.path(b.cell_of_position[static_cast<size_t>(position)]);
  p->path_m.clear();
  for (const int32_t c : p->path_cells) p->path_m.push_back(b.gridCellCentre(c));
}

void refuseBoxedIn(const Bundle& b, const SearchState& s, const Pose2& robot, const Plan& p) {
  if (p.decision.why_none == NoneReason::kNoViewpointReachable && s.exploredCount() < b.cells())
    throw Error(b.dir.string() + ": " + noneReasonText(p.decision.why_none) + " at pose " +
                std::to_string(robot.x_m) + "," + std::to_string(robot.y_m) + "," +
                std::to_string(robot.yaw_rad));
}

Plan planNextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
                  const RobotOptions& r, const DecideOptions& d) {
  Plan p = nextView(b, s, robot, policy, r, d);
  refuseBoxedIn(b, s, robot, p);
  return p;
}

nlohmann::json planToJson(const Plan& p) {
  nlohmann::json j = {
      {"policy", policyName(p.policy)}, {"explored_m2", p.explored_m2}, {"total_m2", p.total_m2}};
  if (p.done()) {
    j["viewpoint"] = nullptr;  // the search is over: nothing reachable adds area
    j["reason"] = noneReasonText(p.decision.why_none);
    return j;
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
  if (p.policy == Policy::kExpectedTime) {
    j["expected_time_s"] = std::isfinite(p.expected_time_s) ? nlohmann::json(p.expected_time_s)
                                                            : nlohmann::json(nullptr);
    j["plan"] = p.sequence;
    j["fallback"] = p.fallback;
  }
  return j;
}

std::string dumpJson(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string planJson(const Plan& p) { return dumpJson(planToJson(p)); }

}  // namespace vantage
