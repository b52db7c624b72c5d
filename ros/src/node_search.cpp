// vantage_node: clouds in, recognition, decisions and move_base goals out.
#include "node.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/file_check.h"

namespace vantage::ros_node {

void Node::onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  const ros::WallTime received = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(cloud_mutex_);
  ++clouds_received_;
  if (pending_cloud_) {  // not taken yet: a newer one replaces it
    ++clouds_superseded_;
    ++clouds_dropped_;
    max_dropped_age_s_ =
        std::max(max_dropped_age_s_, (ros::Time::now() - pending_cloud_->header.stamp).toSec());
  }
  pending_cloud_ = msg;
  pending_received_ = received;
}

void Node::dropCloud(double age_s) {
  std::lock_guard<std::mutex> lock(cloud_mutex_);
  ++clouds_dropped_;
  if (age_s >= 0) max_dropped_age_s_ = std::max(max_dropped_age_s_, age_s);
}

void Node::takeCloud(const ros::TimerEvent&) {
  handleRecognitions();
  sensor_msgs::PointCloud2ConstPtr msg;
  ros::WallTime received;
  {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    msg.swap(pending_cloud_);
    received = pending_received_;
  }
  if (!msg || !bundle_ || state_name_ == State::kEnded) return;
  const double age_s = (ros::Time::now() - msg->header.stamp).toSec();
  if (state_name_ == State::kPaused || state_name_ == State::kWaitingForMoveBase) {
    dropCloud(age_s);
    return;
  }
  if (age_s > max_cloud_age_s_) {
    // A frame this old shows where the robot was, not where it is: never a decision's input.
    {
      std::lock_guard<std::mutex> lock(cloud_mutex_);
      ++clouds_stale_;
    }
    dropCloud(age_s);
    ROS_WARN_THROTTLE(2, "vantage_node: a cloud %.2f s old dropped (~max_cloud_age %.2f s)", age_s,
                      max_cloud_age_s_);
    return;
  }
  last_cloud_age_s_ = age_s;
  useCloud(msg, received);
}

void Node::useCloud(const sensor_msgs::PointCloud2ConstPtr& msg, ros::WallTime received) {
  Eigen::Isometry3d T;
  PointCloud cloud;
  try {
    const auto t = tf_.lookupTransform(map_frame_, msg->header.frame_id, msg->header.stamp,
                                       ros::Duration(std::min(tf_timeout_s_, 0.25)));
    T = toEigen(t.transform);
    cloud = fromMessage(*msg);
  } catch (const tf2::TransformException& e) {
    dropCloud(-1);
    ROS_WARN_THROTTLE(2,
                      "vantage_node: cloud in frame '%s' dropped: no transform to '%s' at "
                      "its stamp (%s)",
                      msg->header.frame_id.c_str(), map_frame_.c_str(), e.what());
    return;
  } catch (const Error& e) {
    dropCloud(-1);
    ROS_WARN_THROTTLE(2, "vantage_node: cloud dropped: %s", e.what());
    return;
  }
  checkCameraHeight(T);
  const ros::WallTime t_observe = ros::WallTime::now();
  const Observation o = observer_->observe(cloud, T, session_->search().exploredMask());
  if (!o.problem.empty()) {
    dropCloud(-1);
    ROS_WARN_THROTTLE(2, "vantage_node: cloud dropped: %s", o.problem.c_str());
    return;
  }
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
  bool changed = at_view;
  if (at_view && goal_viewpoint_ >= 0)
    session_->taken(goal_viewpoint_, o.seen_cells);
  else
    changed = session_->explore(o.new_cells) > 0 || at_view;
  observe_ms_ = (ros::WallTime::now() - t_observe).toSec() * 1000;
  // Only the clouds that changed the search are listed (a robot standing still at 30 Hz adds
  // nothing), so that the records stay small over hours.
  if (changed) {
    applied_.push_back(msg->header.stamp);
    publishExplored();
    ++state_version_;
  }
  views_ += at_view;
  if (at_view) last_decision_.clear();  // the goal in flight is done
  // The next view first, so that the robot is on its way while recognition looks at this
  // cloud; when it finds the object, the goal is cancelled.
  if (at_view || published) decide("cloud", received);
  if (store_ && (at_view || mode_ == "publish_only"))
    queueRecognition({std::move(cloud), T, msg->header.stamp, at_view});
}

void Node::queueRecognition(RecognitionJob job) {
  {
    std::lock_guard<std::mutex> lock(recognition_mutex_);
    // Bounded: a newer frame replaces the waiting ones that were not views.
    for (auto it = recognition_jobs_.begin(); it != recognition_jobs_.end();)
      if (!it->view || recognition_jobs_.size() >= 4) {
        it = recognition_jobs_.erase(it);
        ++recognitions_skipped_;
      } else {
        ++it;
      }
    recognition_jobs_.push_back(std::move(job));
  }
  recognition_cv_.notify_one();
}

void Node::recognitionLoop() {
  for (;;) {
    RecognitionJob job;
    {
      std::unique_lock<std::mutex> lock(recognition_mutex_);
      recognition_cv_.wait(lock, [&] { return stopping_ || !recognition_jobs_.empty(); });
      if (stopping_) return;
      job = std::move(recognition_jobs_.front());
      recognition_jobs_.pop_front();
    }
    const ros::WallTime t0 = ros::WallTime::now();
    try {
      MapRecognitionOptions mo;
      mo.segment.organized = job.cloud.organized();
      mo.k = k_;
      MapRecognition r = recognizeInMap(job.cloud, job.T, bundle_.get(), store_.get(), mo);
      if (!save_clusters_.empty()) saveClusters(job, r);
      std::lock_guard<std::mutex> lock(recognition_mutex_);
      recognition_results_.emplace_back(std::move(r), job.stamp);
      recognition_times_ms_.push_back((ros::WallTime::now() - t0).toSec() * 1000);
      while (recognition_results_.size() > 8) recognition_results_.pop_front();
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5, "vantage_node: recognition failed on this cloud: %s", e.what());
    }
  }
}

void Node::saveClusters(const RecognitionJob& job, const MapRecognition& r) {
  const std::filesystem::path index = save_clusters_ / "clusters.csv";
  for (size_t i = 0; i < r.clusters.size() && i < r.segmentation.clusters.size(); ++i) {
    if (clusters_saved_ >= save_clusters_max_) {
      ROS_WARN_ONCE("vantage_node: ~save_clusters: %d clusters saved, ~save_clusters_max: no more",
                    clusters_saved_);
      return;
    }
    PointCloud c;
    for (const int32_t k : r.segmentation.clusters[i])
      if (k >= 0 && static_cast<size_t>(k) < job.cloud.points.size())
        c.points.push_back(job.cloud.points[static_cast<size_t>(k)]);
    c.width = static_cast<int32_t>(c.points.size());
    c.height = 1;
    c.sensor_pose = job.T;
    const Classification& cl = r.clusters[i].classification;
    char stamp[32], name[128];
    std::snprintf(stamp, sizeof stamp, "%u.%09u", job.stamp.sec, job.stamp.nsec);
    std::snprintf(name, sizeof name, "%s_%02zu_%s.pcd", stamp, i, cl.cls.c_str());
    try {
      const std::filesystem::path file = save_clusters_ / name;
      writeAtomically(
          file, [&](const std::filesystem::path& tmp) { writePcd(tmp, c); }, true, file_kind::kPcd);
      const bool header = !std::filesystem::exists(index);
      std::ofstream csv(index, std::ios::app);
      if (header)
        csv << "file,stamp,class,unknown,votes,k,nearest_distance,map_x,map_y,map_z,points,view\n";
      const Eigen::Vector3d& p = r.centroids_map[i];
      csv << name << ',' << stamp << ',' << cl.cls << ',' << cl.unknown << ',' << cl.votes << ','
          << cl.k << ',' << cl.nearest_distance << ',' << p.x() << ',' << p.y() << ',' << p.z()
          << ',' << c.points.size() << ',' << job.view << '\n';
      finishWrite(csv, index);
      ++clusters_saved_;
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(10, "vantage_node: ~save_clusters: %s", e.what());
      return;
    }
  }
}

void Node::handleRecognitions() {
  std::deque<std::pair<MapRecognition, ros::Time>> results;
  std::deque<double> times;
  {
    std::lock_guard<std::mutex> lock(recognition_mutex_);
    results.swap(recognition_results_);
    times.swap(recognition_times_ms_);
  }
  for (const double ms : times) recognize_ms_.push(ms);
  for (const auto& [r, stamp] : results) recognised(r, stamp);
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

void Node::recognised(const MapRecognition& r, const ros::Time& stamp) {
  {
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
      if (d.is_target)
        targets_.push_back({{"class", d.class_name},
                            {"position", {p.x(), p.y(), p.z()}},
                            {"votes", d.votes},
                            {"k", d.k},
                            {"stamp", {stamp.sec, stamp.nsec}}});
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
      ++state_version_;
      saveState();
    }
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
  if (goal_viewpoint_ != plan.decision.viewpoint) ++state_version_;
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
    latencies_ms_.push(latency_ms);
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
                  {"cloud_age_s", received ? last_cloud_age_s_ : -1.0},
                  {"observe_ms", received ? observe_ms_ : -1.0},
                  {"plan_ms", plan_ms},
                  {"plan", planToJson(plan, *session_)}}
                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  applied_.clear();
  publishDecision(rec.data);
  publishViewpoints(plan);
  if (mode_ == "publish_only") {
    setState(State::kPublished, "");
  } else {
    sendGoal(view, State::kMoving);
  }
  saveState();
}

void Node::publishDecision(const std::string& record) {
  std_msgs::String rec;
  rec.data = record;
  decision_pub_.publish(rec);
  last_decision_ = record;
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
  // While tf is missing the search is paused, but move_base's answer still counts: it is
  // applied to the state the search resumes in.
  const bool paused = state_name_ == State::kPaused;
  const State current = paused ? paused_from_ : state_name_;
  if (current == State::kReturningHome) {
    setState(State::kEnded, end_reason_ + (s == actionlib::SimpleClientGoalState::SUCCEEDED
                                               ? "; back home"
                                               : "; could not return home (" + s.toString() + ")"));
    return;
  }
  if (current != State::kMoving) return;
  if (s == actionlib::SimpleClientGoalState::SUCCEEDED) {
    arrived_ = ros::Time::now();
    if (paused)
      paused_from_ = State::kAwaitingCloud;
    else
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
  ++state_version_;
  if (goal_viewpoint_ >= 0) session_->blacklist(goal_viewpoint_);
  ++goal_seq_;  // whatever the cancelled goal reports later is stale
  decide("goal_" + why, std::nullopt);
}

}  // namespace vantage::ros_node
