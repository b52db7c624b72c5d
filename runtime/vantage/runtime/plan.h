#pragma once
/// @file plan.h
/// One next-best-view decision as every front end reports it: the command line (`vantage plan`),
/// the Python module and the ROS node all call planNextView() and describe it with planJson(),
/// so that they agree to the byte. A search over many decisions is a SearchSession (session.h).
#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vantage/runtime/search.h"

namespace vantage {

struct Plan {
  Policy policy = Policy::kViewpointTime;
  Decision decision;                          ///< viewpoint −1: the search is over (why_none)
  Pose2 view;                                 ///< where the chosen view puts the robot
  std::vector<int32_t> path_cells;            ///< viewpoint-grid cells from the robot to the view
  std::vector<std::array<double, 2>> path_m;  ///< their centres
  double explored_m2 = 0, total_m2 = 0;       ///< before the view is taken
  // Policy::kExpectedTime only:
  std::vector<int64_t> sequence;  ///< the planned views, first to last (the first is the view)
  /// The plan's modelled expected time to find from now (s), NaN for the other policies and
  /// where expected_time fell back to viewpoint_time (no key view sees unexplored prior mass).
  double expected_time_s = std::numeric_limits<double>::quiet_NaN();
  bool fallback = false;
  bool done() const { return decision.viewpoint < 0; }
};

/// Travel times from `robot`, then decide() (viewpoint_time: decideNearestFirst, the same
/// decision), with the view's pose and path. A plan with no view says why (decision.why_none).
/// @throws Error when the pose is off the grid or not navigable.
Plan nextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
              const RobotOptions& r = {}, const DecideOptions& d = {});
/// The view's pose and its path from `tt` into p (p->decision chosen).
void fillPath(const Bundle& b, const TravelTimes& tt, Plan* p);
/// @throws Error when the plan has no view because nothing is reachable from `robot` while
///         unexplored cells remain (a robot boxed in), with the pose in the message.
void refuseBoxedIn(const Bundle& b, const SearchState& s, const Pose2& robot, const Plan& p);
/// nextView(), and a robot boxed in is an error.
/// @throws Error as nextView(), or when unexplored cells remain but no viewpoint is reachable
///         from the pose (the message says so, with the pose).
Plan planNextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
                  const RobotOptions& r = {}, const DecideOptions& d = {});

/// The decision as JSON, what `vantage plan` prints: policy, explored_m2, total_m2, and
/// viewpoint {index, x_m, y_m, yaw_rad}, score, new_area_m2, time_s, path_length_m, path_m — or
/// viewpoint null and reason when the search is over; expected_time adds expected_time_s, plan
/// (its views) and fallback. Front ends add their keys to it.
nlohmann::json planToJson(const Plan& p);
/// JSON text as vantage prints it (2-space indent, invalid UTF-8 replaced).
std::string dumpJson(const nlohmann::json& j);
/// dumpJson(planToJson(p)).
std::string planJson(const Plan& p);

}  // namespace vantage
