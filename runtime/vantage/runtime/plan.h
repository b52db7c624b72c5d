#pragma once
/// @file plan.h
/// One next-best-view decision as every front end reports it: the command line (`vantage plan`),
/// the Python module and the ROS node all call planNextView() and describe it with planJson(),
/// so that they agree to the byte.
#include <array>
#include <string>
#include <vector>

#include "vantage/runtime/search.h"

namespace vantage {

struct Plan {
  Policy policy = Policy::kViewpointTime;
  Decision decision;                          ///< viewpoint −1: the search is over (why_none)
  Pose2 view;                                 ///< where the chosen view puts the robot
  std::vector<std::array<double, 2>> path_m;  ///< grid-cell centres from the robot to the view
  double explored_m2 = 0, total_m2 = 0;       ///< before the view is taken
  bool done() const { return decision.viewpoint < 0; }
};

/// Travel times from `robot`, then decide().
/// @throws Error when the pose is off the grid or not navigable, or when unexplored cells remain
///         but no viewpoint is reachable from it (a robot boxed in: the message says so).
Plan planNextView(const Bundle& b, const SearchState& s, const Pose2& robot, Policy policy,
                  const RobotOptions& r = {}, const DecideOptions& d = {});

/// The decision as JSON text (2-space indent), what `vantage plan` prints: policy, explored_m2,
/// total_m2, and viewpoint {index, x_m, y_m, yaw_rad}, score, new_area_m2, time_s,
/// path_length_m, path_m — or viewpoint null and reason when the search is over.
std::string planJson(const Plan& p);

}  // namespace vantage
