// vantage_node: clouds in, recognition, decisions and move_base goals out.
#include "node.h"

namespace vantage::ros_node {

void Node::onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  const ros::WallTime received = ros::WallTime::now();
  ++clouds_received_;
  if (!bundle_ || state_name_ == State::kEnded) return;
  Eigen::Isometry3d T;
  PointCloud cloud;
  try {
    const auto t = tf_.lookupTransform(map_frame_, msg->header.frame_id, msg->header.stamp,
                                       ros::Duration(tf_timeout_s_));
    T = toEigen(t.transform);
    cloud = fromMessage(*msg);
  } catch (const tf2::TransformException& e) {
    ++clouds_dropped_;
    ROS_WARN_THROTTLE(2,
                      "vantage_node: cloud in frame '%s' dropped: no transform to '%s' at "
                      "its stamp (%s)",
                      msg->header.frame_id.c_str(), map_frame_.c_str(), e.what());
    return;
  } catch (const Error& e) {
    ++clouds_dropped_;
    ROS_WARN_THROTTLE(2, "vantage_node: cloud dropped: %s", e.what());
    return;
  }
  checkCameraHeight(T);
  const ros::WallTime t_observe = ros::WallTime::now();
  const Observation o = observer_->observe(cloud, T, session_->search().exploredMask());
  if (!o.problem.empty()) {
    ++clouds_dropped_;
    ROS_WARN_THROTTLE(2, "vantage_node: cloud dropped: %s", o.problem.c_str());
    return;
  }
  applied_.push_back(msg->header.stamp);
  // The view's cloud: at the goal move_base reached, or (publish_only, where whoever drives the
  // robot does not tell) taken within the tolerances of the published view.
  const bool published = mode_ == "publish_only" && state_name_ == State::kPublished;
  const bool at_view = (state_name_ == State::kAwaitingCloud &&
                        (msg->header.stamp >= arrived_ || atGoal(msg->header.stamp))) ||
                       (published && goal_viewpoint_ >= 0 &&
                        std::find(session_->views().begin(), session_->views().end(),
                                  goal_viewpoint_) == session_->views().end() &&
                        atGoal(msg->header.stamp));
  // As the simulator does: a view taken is not taken again, and cells it should have shown but
  // did not, give_up_after views running, are given up. A frame away from a view only explores.
  if (at_view && goal_viewpoint_ >= 0)
    session_->taken(goal_viewpoint_, o.seen_cells);
  else
    session_->explore(o.new_cells);
  observe_ms_ = (ros::WallTime::now() - t_observe).toSec() * 1000;
  publishExplored();
  views_ += at_view;
  // The next view first, so that the robot is on its way while recognition looks at this
  // cloud; when it finds the object, the goal is cancelled.
  if (at_view || published) decide("cloud", received);
  if (store_ && (at_view || mode_ == "publish_only")) {
    const ros::WallTime t_recognise = ros::WallTime::now();
    recognise(cloud, T, msg->header.stamp);
    recognize_ms_.push_back((ros::WallTime::now() - t_recognise).toSec() * 1000);
  }
}

bool Node::atGoal(const ros::Time& stamp) {
  if (!goal_pose_) return false;
  try {
    const Pose2 p = robotPoseAt(stamp);
    return std::hypot(p.x_m - goal_pose_->x_m, p.y_m - goal_pose_->y_m) <= xy_tolerance_m_ &&
           std::abs(std::remainder(p.yaw_rad - goal_pose_->yaw_rad, 2 * M_PI)) <=
               yaw_tolerance_rad_;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

void Node::checkCameraHeight(const Eigen::Isometry3d& T) {
  if (camera_checked_) return;
  camera_checked_ = true;
  const auto& m = bundle_->manifest.camera;
  const double baked = m.floor_height_m + m.height_m;
  if (std::abs(T.translation().z() - baked) > 0.05)
    ROS_WARN(
        "vantage_node: the camera is at z = %.2f m in %s, the bundle was baked for %.2f m: "
        "views will show other cells than planned (re-bake with the robot's camera "
        "height)",
        T.translation().z(), map_frame_.c_str(), baked);
}

void Node::recognise(const PointCloud& cloud, const Eigen::Isometry3d& T, const ros::Time& stamp) {
  try {
    MapRecognitionOptions mo;
    mo.segment.organized = cloud.organized();
    mo.k = k_;
    const MapRecognition r = recognizeInMap(cloud, T, bundle_.get(), store_.get(), mo);
    vantage_ros::DetectionArray out;
    out.header.stamp = stamp;
    out.header.frame_id = map_frame_;
    std::optional<Eigen::Vector3d> target;
    for (size_t i = 0; i < r.clusters.size(); ++i) {
      const RecognizedCluster& rc = r.clusters[i];
      vantage_ros::Detection d;
      d.class_name = rc.classification.cls;
      const Eigen::Vector3d& p = r.centroids_map[i];
      d.pose.header = out.header;
      d.pose.pose.position.x = p.x();
      d.pose.pose.position.y = p.y();
      d.pose.pose.position.z = p.z();
      d.pose.pose.orientation.w = 1;
      d.votes = rc.classification.votes;
      d.k = rc.classification.k;
      d.nearest_distance = static_cast<float>(rc.classification.nearest_distance);
      d.points = static_cast<int32_t>(rc.points);
      d.is_target = !rc.classification.unknown && rc.classification.cls == object_;
      if (d.is_target && !target) target = p;
      out.detections.push_back(d);
    }
    detections_pub_.publish(out);
    if (target && !found_) {
      found_ = true;
      char where[96];
      std::snprintf(where, sizeof where, " at (%.2f, %.2f, %.2f)", target->x(), target->y(),
                    target->z());
      ROS_INFO("vantage_node: recognised the %s%s", object_.c_str(), where);
      const std::string reason = "found the " + object_ + where;
      if (state_name_ == State::kEnded) {
        setState(State::kEnded, reason);  // in the search's last view
      } else if (state_name_ != State::kReturningHome) {
        if (move_base_ && state_name_ == State::kMoving) move_base_->cancelGoal();
        ++goal_seq_;  // what the cancelled goal reports is stale
        finish(reason);
      }
    }
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(5, "vantage_node: recognition failed on this cloud: %s", e.what());
  }
}

void Node::decide(const std::string& trigger, std::optional<ros::WallTime> received) {
  const auto pose = robotPose();
  if (!pose) {
    setState(State::kWaitingForPose, "no robot pose");
    return;
  }
  Plan plan;
  const ros::WallTime t_plan = ros::WallTime::now();
  try {
    plan = session_->plan(*pose);
  } catch (const Error& e) {
    ROS_WARN("vantage_node: %s", e.what());
    finish(e.what());
    return;
  }
  const double plan_ms = (ros::WallTime::now() - t_plan).toSec() * 1000;
  ++decisions_;
  if (plan.done()) {
    finish(noneReasonText(plan.decision.why_none));
    return;
  }
  goal_viewpoint_ = plan.decision.viewpoint;
  goal_pose_ = plan.view;
  const geometry_msgs::PoseStamped view = poseInMap(plan.view);
  next_view_pub_.publish(view);
  std_msgs::Float64 tilt;
  tilt.data = bundle_->viewTilt(goal_viewpoint_);
  next_tilt_pub_.publish(tilt);
  double latency_ms = -1;
  if (received) {
    latency_ms = (ros::WallTime::now() - *received).toSec() * 1000;
    latencies_ms_.push_back(latency_ms);
  }
  path_pub_.publish(pathInMap(plan, view.header));
  json applied = json::array();
  for (const auto& t : applied_) applied.push_back({t.sec, t.nsec});
  std_msgs::String rec;
  rec.data = json{{"trigger", trigger},
                  {"robot_pose", {pose->x_m, pose->y_m, pose->yaw_rad}},
                  {"policy", policy_name_},
                  {"blacklist", session_->excluded()},  // failed goals and views taken
                  {"failed_goals", session_->failed()},
                  {"given_up_cells", session_->givenUp()},
                  {"applied_clouds", applied},
                  {"latency_ms", latency_ms},
                  {"observe_ms", received ? observe_ms_ : -1.0},
                  {"plan_ms", plan_ms},
                  {"plan", planToJson(plan, *session_)}}
                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  decision_pub_.publish(rec);
  publishViewpoints(plan);
  if (mode_ == "publish_only") {
    setState(State::kPublished, "");
    return;
  }
  sendGoal(view, State::kMoving);
}

geometry_msgs::PoseStamped Node::poseInMap(const Pose2& pose) const {
  geometry_msgs::PoseStamped p;
  p.header.stamp = ros::Time::now();
  p.header.frame_id = map_frame_;
  p.pose.position.x = pose.x_m;
  p.pose.position.y = pose.y_m;
  p.pose.orientation = yawQuaternion(pose.yaw_rad);
  return p;
}

nav_msgs::Path Node::pathInMap(const Plan& plan, const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  for (const auto& xy : plan.path_m) {
    geometry_msgs::PoseStamped p;
    p.header = header;
    p.pose.position.x = xy[0];
    p.pose.position.y = xy[1];
    p.pose.orientation.w = 1;
    path.poses.push_back(p);
  }
  return path;
}

void Node::sendGoal(const geometry_msgs::PoseStamped& target, State next) {
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose = target;
  const int64_t seq = ++goal_seq_;
  goal_sent_ = ros::Time::now();
  ++goals_sent_;
  setState(next, "");
  move_base_->sendGoal(
      goal, [this, seq](const actionlib::SimpleClientGoalState& s,
                        const move_base_msgs::MoveBaseResultConstPtr&) { onGoalDone(seq, s); });
}

void Node::onGoalDone(int64_t seq, const actionlib::SimpleClientGoalState& s) {
  if (seq != goal_seq_) return;  // an older goal, replaced or cancelled by us
  if (state_name_ == State::kReturningHome) {
    setState(State::kEnded, end_reason_ + (s == actionlib::SimpleClientGoalState::SUCCEEDED
                                               ? "; back home"
                                               : "; could not return home (" + s.toString() + ")"));
    return;
  }
  if (state_name_ != State::kMoving) return;
  if (s == actionlib::SimpleClientGoalState::SUCCEEDED) {
    arrived_ = ros::Time::now();
    setState(State::kAwaitingCloud, "");
    return;
  }
  ROS_WARN("vantage_node: move_base %s the goal to viewpoint %lld: blacklisted",
           s.toString().c_str(), static_cast<long long>(goal_viewpoint_));
  // Not from inside actionlib's done callback: a goal sent there is marked done at once
  // ("BUG: Got a transition to CommState [ACTIVE] when in SimpleGoalState [DONE]").
  failed_goal_ = s.toString();
}

void Node::goalFailed(const std::string& why) {
  ++goals_failed_;
  if (goal_viewpoint_ >= 0) session_->blacklist(goal_viewpoint_);
  ++goal_seq_;  // whatever the cancelled goal reports later is stale
  decide("goal_" + why, std::nullopt);
}

}  // namespace vantage::ros_node
