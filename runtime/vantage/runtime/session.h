#pragma once
/// @file session.h
/// One object search, the unit every front end drives: `vantage plan` and `vantage sim`, the ROS
/// node and Python's `vantage.Search`. The session holds what a search has done so far (the
/// explored mask, the views taken, the misses and the cells given up, the camera's tilt, the
/// viewpoints that failed) and what it was asked for (bundle, robot, policy, region); next()
/// plans from it and taken() records a view. Its inputs are validated here, once, so that each
/// front end refuses the same input with the same words (option fields named as in Error).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/runtime/expected_time.h"
#include "vantage/runtime/plan.h"
#include "vantage/runtime/prior.h"
#include "vantage/runtime/search.h"

namespace vantage {

/// What a session is asked for; fixed for its life (reset() keeps it).
struct SessionOptions {
  Policy policy = Policy::kViewpointTime;
  RobotOptions robot;
  FrontierOptions frontier;  ///< for Policy::kFrontierClusters
  /// A cell V promised, never seen from this many views that should have shown it, is given up
  /// (marked explored, never "seen"), as a robot stops chasing a cell it cannot make out.
  int give_up_after = 3;
  /// Where the object is believed to be (per container cell); empty: the bundle's own
  /// (bundlePrior: its object's weights, or uniform). expected_time plans with it; every
  /// policy's expected time to find is measured against it.
  Prior prior{{}, nullptr};
  ExpectedTimeOptions expected_time;  ///< for Policy::kExpectedTime
  /// @param[out] error why not (naming the field), when given.
  bool isValid(std::string* error) const;
};

/// What one view added to the search (taken()).
struct ViewTaken {
  int64_t viewpoint = -1;
  std::vector<int32_t> new_cells;  ///< explored by this view's cells, in the order given
  std::vector<int32_t> given_up;   ///< cells V promised from here and the sensor missed too often
};

/// A session's state as a robot saves it between runs (state() / restore()): what was done, and
/// the bundle it was done on. toJson()/fromJson() give it as a file.
struct SessionState {
  std::string bundle_manifest_sha256;          ///< of the bundle's manifest.json
  int64_t cells = 0, viewpoints = 0;           ///< the bundle's sizes, checked on restore
  std::vector<int32_t> explored;               ///< explored container cells, ascending
  std::vector<std::array<int32_t, 2>> misses;  ///< (cell, views that missed it), cell ascending
  std::vector<int64_t> views, failed;          ///< views taken; viewpoints that failed (goals)
  std::vector<int32_t> given_up;
  double camera_tilt_rad = 0;
  std::vector<std::array<double, 2>> region;
  std::string toJson() const;
  /// @throws Error naming what is wrong when `text` is not a session state.
  static SessionState fromJson(const std::string& text);
};

class SearchSession {
 public:
  /// @throws Error when the options are not valid (SessionOptions::isValid's words).
  explicit SearchSession(const Bundle& b, SessionOptions options = {});

  /// The next view from `robot` under the session's policy (or `policy`): the views taken and
  /// the failed ones are never chosen again, the camera tilts from where the last view left it,
  /// only viewpoints inside the region count. A plan with no view (done()) says why in
  /// decision.why_none.
  /// @throws Error when the pose is off the grid or not on a navigable cell.
  Plan next(const Pose2& robot) const { return next(robot, options_.policy); }
  Plan next(const Pose2& robot, Policy policy) const;
  /// next(), for a caller that asks once (vantage plan, Search.next_view, the node): a robot boxed
  /// in (unexplored cells left, no viewpoint reachable) is an error, with the pose in it.
  Plan plan(const Pose2& robot) const { return plan(robot, options_.policy); }
  Plan plan(const Pose2& robot, Policy policy) const;

  /// A view taken at `viewpoint` that showed `seen` (container cells; duplicates and cells
  /// explored before are fine): they become explored, the view is not chosen again, the camera
  /// keeps its tilt, and cells V promised from here but not shown get one more miss.
  /// @throws Error when the viewpoint or a cell is not the bundle's.
  ViewTaken taken(int64_t viewpoint, const std::vector<int32_t>& seen);
  /// taken() with the ideal sensor: exactly the bake's row of V.
  ViewTaken taken(int64_t viewpoint);
  /// Cells seen away from a view (a frame on the way): explored, nothing else recorded.
  /// @return how many were new. @throws Error for a cell not the bundle's.
  int64_t explore(const std::vector<int32_t>& cells);

  /// A viewpoint never to choose (a goal that failed). @throws Error naming `blacklist`.
  void blacklist(int64_t viewpoint);
  /// The camera's tilt now (radians, beyond the mount's pitch). @throws Error naming
  /// `camera_tilt_deg` unless finite and within ±90°.
  void setCameraTilt(double tilt_rad);
  /// Only viewpoints inside this polygon (≥ 3 finite corners); empty: everywhere.
  /// @throws Error naming `region`.
  void setRegion(std::vector<std::array<double, 2>> region);
  /// @throws Error when the mask's size is not the bundle's cell count.
  void setExploredMask(const std::vector<uint8_t>& mask);
  /// Back to nothing explored, no view taken, no blacklist, the camera level; options and
  /// region kept.
  void reset();

  SessionState state() const;
  /// @throws Error when the state is of another bundle (or not consistent with this one); the
  ///         session is unchanged then.
  void restore(const SessionState& state);

  const Bundle& bundle() const { return *b_; }
  const SessionOptions& options() const { return options_; }
  const SearchState& search() const { return state_; }
  const std::vector<int64_t>& views() const { return views_; }
  const std::vector<int64_t>& failed() const { return failed_; }
  const std::vector<int32_t>& givenUp() const { return given_up_; }
  double cameraTilt() const { return camera_tilt_rad_; }
  const std::vector<std::array<double, 2>>& region() const { return region_; }
  /// The viewpoints next() never chooses: the failed ones, then the views taken.
  std::vector<int64_t> excluded() const;
  /// The prior the session measures and plans with (the options', or the bundle's).
  const Prior& prior() const { return prior_; }
  /// expected_time's key views and travel table, made on first use (seconds on a big bundle).
  const ExpectedTimePlanner& expectedTimePlanner() const;
  /// Explored share of the container area (0 for a bundle without any).
  double coverage() const;

 private:
  DecideOptions decideOptions() const;
  void checkCell(int32_t cell) const;
  Plan nextExpectedTime(const Pose2& robot) const;

  const Bundle* b_;
  SessionOptions options_;
  SearchState state_;
  std::vector<uint8_t> misses_;
  std::vector<int64_t> views_, failed_;
  std::vector<int32_t> given_up_;
  double camera_tilt_rad_ = 0;
  std::vector<std::array<double, 2>> region_;
  Prior prior_;
  // expected_time's planner (built once) and its last plan, which seeds the next one: caches,
  // not state (a plan from any state needs neither).
  mutable std::shared_ptr<const ExpectedTimePlanner> planner_;
  mutable std::vector<int64_t> last_sequence_;
};

/// planToJson(p) with the session's prior (its source: "prior"), what every front end prints.
nlohmann::json planToJson(const Plan& p, const SearchSession& s);

/// The sha256 of a bundle's manifest.json, which names every other file's hash: what a session
/// state records to tell its bundle.
std::string bundleIdentity(const Bundle& b);

}  // namespace vantage
