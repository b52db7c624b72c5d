// vantage_node: parameters, start-up, the timer, the search's end, and the services.
#include "node.h"

#include <cstdlib>

#include "vantage/core/hash.h"

namespace vantage::ros_node {

namespace {

/// ~state_file's default: $ROS_HOME (or ~/.ros)/vantage/NODE.state.json, NODE the node's name.
std::filesystem::path defaultStateFile() {
  std::filesystem::path home;
  if (const char* r = std::getenv("ROS_HOME"); r && *r)
    home = r;
  else if (const char* h = std::getenv("HOME"); h && *h)
    home = std::filesystem::path(h) / ".ros";
  else
    return {};
  std::string name = ros::this_node::getName();
  for (char& c : name)
    if (c == '/') c = '_';
  if (!name.empty() && name[0] == '_') name.erase(0, 1);
  return home / "vantage" / (name + ".state.json");
}

}  // namespace

Node::~Node() {
  if (cloud_spinner_) cloud_spinner_->stop();
  {
    std::lock_guard<std::mutex> lock(recognition_mutex_);
    stopping_ = true;
  }
  recognition_cv_.notify_all();
  if (recognition_thread_.joinable()) recognition_thread_.join();
}

bool Node::start() {
  const std::string bundle_path = pnh_.param<std::string>("bundle", "");
  policy_name_ = pnh_.param<std::string>("policy", "viewpoint_time");
  object_ = pnh_.param<std::string>("object", "");
  const std::string models = pnh_.param<std::string>("models", "");
  map_frame_ = pnh_.param<std::string>("map_frame", "map");
  robot_frame_ = pnh_.param<std::string>("robot_frame", "base_link");
  mode_ = pnh_.param<std::string>("mode", "move_base");
  return_home_ = pnh_.param("return_home", false);
  try {
    // Every number checked at start, named as the launch file names it: a negative timeout, a
    // tolerance of a kilometre or a string where a number belongs is one FATAL line, not a
    // default taken in silence (roscpp's param() returns the default on a wrong type).
    goal_timeout_s_ = numberParam("goal_timeout", 120.0, 0, 3600, "s");
    cloud_timeout_s_ = numberParam("cloud_timeout", 5.0, 0, 3600, "s");
    tf_timeout_s_ = numberParam("tf_timeout", 1.0, 0, 60, "s");
    max_cloud_age_s_ = numberParam("max_cloud_age", 1.0, 0, 3600, "s");
    progress_timeout_s_ = numberParam("progress_timeout", 30.0, 0, 3600, "s");
    xy_tolerance_m_ = numberParam("xy_goal_tolerance", 0.25, 0, 5, "m");
    yaw_tolerance_rad_ = numberParam("yaw_goal_tolerance", 0.2, 0, M_PI, "rad");
    const double k = numberParam("k", 0, -1, 1000, "(0: the store's K)");
    if (k != std::floor(k)) throw Error("~k " + std::to_string(k) + ": must be a whole number");
    k_ = static_cast<int>(k);
    SessionOptions so = sessionParams();
    if (bundle_path.empty())
      throw Error("~bundle is not set: give the bake bundle folder (vantage bake ... -o DIR)");
    if (mode_ != "move_base" && mode_ != "publish_only")
      throw Error("~mode '" + mode_ + "': expected move_base or publish_only");
    try {
      so.policy = parsePolicy(policy_name_);
    } catch (const Error& e) {
      throw Error(std::string("~policy: ") + e.what());
    }
    bundle_ = std::make_unique<Bundle>(Bundle::load(bundle_path));
    // ~prior: one weight per container cell (.npy); without it, the bundle's own prior.
    if (const std::string prior = pnh_.param<std::string>("prior", ""); !prior.empty())
      so.prior = readPrior(*bundle_, prior);
    warnIfOtherRobot();
    observer_ = std::make_unique<CloudObserver>(*bundle_);
    session_ = std::make_unique<SearchSession>(*bundle_, so);
    session_->setRegion(regionParam());
    session_->setCameraTilt(numberParam("camera_tilt_deg", 0.0, -1e9, 1e9, "deg") * M_PI / 180.0);
    if (!object_.empty()) {
      if (models.empty())
        throw Error("~object " + object_ + " needs ~models (a model store: vantage train)");
      store_ = std::make_unique<ModelStore>(ModelStore::load(models));
      if (store_->classIndex(object_) < 0)
        throw Error("~object " + object_ + " is not a class of the model store " + models);
      store_identity_ = sha256File(store_->dir() / "manifest.json");
    }
    if (const std::string dir = pnh_.param<std::string>("save_clusters", ""); !dir.empty()) {
      if (!store_)
        throw Error("~save_clusters " + dir +
                    " needs ~object and ~models (recognition segments "
                    "the clusters it saves)");
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec || !std::filesystem::is_directory(dir, ec))
        throw Error("~save_clusters " + dir + ": not a folder that can be made (" +
                    (ec ? ec.message() : std::string("a file is there")) + ")");
      save_clusters_ = dir;
      save_clusters_max_ =
          static_cast<int>(numberParam("save_clusters_max", 10000, 0, 1e7, "files"));
    }
    // The search so far, saved after every view: "" turns it off.
    const std::string state = pnh_.param<std::string>("state_file", "~");
    state_file_ = state == "~" ? defaultStateFile() : std::filesystem::path(state);
    resumeFromState();
  } catch (const std::exception& e) {
    // What is logged before a listener has connected to this node's /rosout is lost: wait (up
    // to 5 s) until every subscriber the master lists for /rosout (the rosout node, and anyone
    // listening directly) is connected to the publication rosconsole shares, then say it once.
    const ros::Publisher rosout = nh_.advertise<rosgraph_msgs::Log>("/rosout", 1);
    for (int i = 0; i < 50 && rosout.getNumSubscribers() < std::max<size_t>(1, rosoutListeners());
         ++i)
      ros::WallDuration(0.1).sleep();
    ROS_FATAL("vantage_node: %s", forNode(e).c_str());
    ros::WallDuration(0.5).sleep();
    return false;
  }
  advertise();
  if (store_) recognition_thread_ = std::thread([this] { recognitionLoop(); });
  if (mode_ == "move_base")
    move_base_ = std::make_unique<MoveBase>(
        nh_, pnh_.param<std::string>("move_base_action", "move_base"), false);
  publishMaps();
  publishExplored();
  timer_ = nh_.createTimer(ros::Duration(0.1), &Node::onTimer, this);
  cloud_timer_ = nh_.createTimer(ros::Duration(0.01), &Node::takeCloud, this);
  ROS_INFO(
      "vantage_node: bundle %s (%lld viewpoints, %lld container cells, %.2f m2), policy %s,"
      " mode %s, robot %s%s",
      bundle_path.c_str(), static_cast<long long>(bundle_->viewpoints()),
      static_cast<long long>(bundle_->cells()), session_->search().totalAreaM2(),
      policy_name_.c_str(), mode_.c_str(),
      robot_name_.empty() ? "(no profile: the default speeds)" : robot_name_.c_str(),
      object_.empty() ? "" : (", looking for " + object_).c_str());
  return true;
}

double Node::numberParam(const std::string& name, double fallback, double lo, double hi,
                         const std::string& unit) const {
  XmlRpc::XmlRpcValue v;
  if (!pnh_.getParam(name, v)) return fallback;
  double x = 0;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    x = static_cast<double>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    x = static_cast<int>(v);
  else
    throw Error("~" + name + ": must be a number (" + unit + "), got " +
                (v.getType() == XmlRpc::XmlRpcValue::TypeString
                     ? "'" + printable(static_cast<std::string&>(v), 60) + "'"
                     : printable(v.toXml(), 60)));
  if (!(x > lo && x <= hi))
    throw Error("~" + name + " " + std::to_string(x) + ": must be in (" + std::to_string(lo) +
                ", " + std::to_string(hi) + "] " + unit);
  return x;
}

SessionOptions Node::sessionParams() {
  SessionOptions so;
  const double give_up = numberParam("give_up_after", 3, 0, 255, "views");
  if (give_up != std::floor(give_up))
    throw Error("~give_up_after " + std::to_string(give_up) + ": must be a whole number of views");
  so.give_up_after = static_cast<int>(give_up);
  RobotOptions& robot = so.robot;
  if (const std::string name = pnh_.param<std::string>("robot", ""); !name.empty()) {
    const RobotProfile profile = loadRobotProfile(name);
    robot = profile.motion;
    robot_name_ = profile.name;
  }
  robot.v_lin_mps = numberParam("v_lin_mps", robot.v_lin_mps, 0, 100, "m/s");
  robot.omega_radps = numberParam("omega_radps", robot.omega_radps, 0, 100, "rad/s");
  robot.t_dwell_s = numberParam("t_dwell_s", robot.t_dwell_s, 0, 3600, "s");
  robot.tilt_radps = numberParam("tilt_radps", robot.tilt_radps, 0, 100, "rad/s");
  return so;
}

void Node::advertise() {
  auto latched = [&](auto type, const std::string& topic) {
    return pnh_.advertise<decltype(type)>(topic, 1, true);
  };
  potential_pub_ = latched(nav_msgs::OccupancyGrid{}, "potential_map");
  strength_pub_ = latched(nav_msgs::OccupancyGrid{}, "strength");
  explored_pub_ = latched(visualization_msgs::MarkerArray{}, "explored");
  viewpoints_pub_ = latched(visualization_msgs::MarkerArray{}, "viewpoints");
  next_view_pub_ = latched(geometry_msgs::PoseStamped{}, "next_view");
  // For bundles baked with tilts (a pan/tilt unit, a head): the next view's camera tilt,
  // radians beyond the mount's pitch, for the unit's controller.
  next_tilt_pub_ = latched(std_msgs::Float64{}, "next_tilt");
  path_pub_ = latched(nav_msgs::Path{}, "path");
  detections_pub_ = latched(vantage_ros::DetectionArray{}, "detections");
  status_pub_ = latched(vantage_ros::Status{}, "status");
  decision_pub_ = latched(std_msgs::String{}, "decision");
  // Clouds on their own queue and thread, which only keeps the newest: a 30 Hz driver never
  // waits behind a decision, and nothing queues up while the main thread works.
  ros::NodeHandle cloud_nh;
  cloud_nh.setCallbackQueue(&cloud_queue_);
  // roscpp's own queue holds a few, which the thread takes at once: none is lost uncounted.
  cloud_sub_ = cloud_nh.subscribe("cloud", 4, &Node::onCloud, this);
  cloud_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &cloud_queue_);
  cloud_spinner_->start();
  reset_srv_ = pnh_.advertiseService("reset", &Node::onReset, this);
  plan_srv_ = pnh_.advertiseService("plan_once", &Node::onPlanOnce, this);
  blacklist_srv_ = pnh_.advertiseService("blacklist", &Node::onBlacklist, this);
}

void Node::warnIfOtherRobot() const {
  if (robot_name_.empty()) return;
  if (const std::string w = otherRobotWarning(*bundle_, robot_name_); !w.empty())
    ROS_WARN("vantage_node: %s", forNode(Error(w, {"robot_profile"})).c_str());
}

std::vector<std::array<double, 2>> Node::regionParam() const {
  XmlRpc::XmlRpcValue v;
  if (!pnh_.getParam("region", v)) return {};
  const std::string expected = "~region: expected a list of [x, y] corners in metres";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw Error(expected);
  std::vector<std::array<double, 2>> region;
  auto number = [&](XmlRpc::XmlRpcValue& x) {
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
    if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<double>(int(x));
    throw Error(expected);
  };
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() != 2) throw Error(expected);
    region.push_back({number(v[i][0]), number(v[i][1])});
  }
  return region;
}

const char* Node::stateName(State s) {
  switch (s) {
    case State::kWaitingForPose:
      return "waiting_for_pose";
    case State::kMoving:
      return "moving";
    case State::kAwaitingCloud:
      return "awaiting_cloud";
    case State::kPublished:
      return "published";
    case State::kReturningHome:
      return "returning_home";
    case State::kEnded:
      return "ended";
    case State::kPaused:
      return "paused";
    case State::kWaitingForMoveBase:
      return "waiting_for_move_base";
  }
  return "";
}

Pose2 Node::robotPoseAt(const ros::Time& stamp) const {
  const Eigen::Isometry3d T =
      toEigen(tf_.lookupTransform(map_frame_, robot_frame_, stamp).transform);
  const Eigen::Vector3d x = T.linear().col(0);
  return Pose2{T.translation().x(), T.translation().y(), std::atan2(x.y(), x.x())};
}

std::optional<Pose2> Node::robotPose() {
  try {
    return robotPoseAt(ros::Time(0));
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(5, "vantage_node: no robot pose (%s -> %s): %s", map_frame_.c_str(),
                      robot_frame_.c_str(), e.what());
    return std::nullopt;
  }
}

void Node::onTimer(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  if ((now - last_status_).toSec() > 1.0) publishStatus();
  if (state_name_ == State::kEnded) return;
  if (watchMoveBase() || watchTf(now)) return;
  if (!failed_goal_.empty()) {
    const std::string why = failed_goal_;
    failed_goal_.clear();
    goalFailed(why);
  }
  if (state_name_ == State::kWaitingForPose) {
    if (move_base_ && !move_base_->isServerConnected()) {
      ROS_WARN_THROTTLE(5, "vantage_node: waiting for the move_base action server");
      return;
    }
    if (const auto pose = robotPose()) {
      if (resume_pending_) {  // the goal in flight when the node stopped, or the next one
        resume_pending_ = false;
        if (started_.isZero()) started_ = now;
        if (!last_decision_.empty())
          resendGoal();
        else
          decide("resume", std::nullopt);
        return;
      }
      // The robot looks before it moves: the first cloud at the start pose is the first view.
      if (!home_) home_ = *pose;
      if (started_.isZero()) started_ = now;
      arrived_ = now;
      goal_viewpoint_ = -1;
      goal_pose_ = home_;
      setState(State::kAwaitingCloud, "the first cloud at the start pose");
    }
  } else if (state_name_ == State::kMoving && goal_timeout_s_ > 0 &&
             (now - goal_sent_).toSec() > goal_timeout_s_) {
    ROS_WARN(
        "vantage_node: goal to viewpoint %lld not reached in %.0f s: cancelled and "
        "blacklisted",
        static_cast<long long>(goal_viewpoint_), goal_timeout_s_);
    move_base_->cancelGoal();
    goalFailed("timed out");
  } else if (state_name_ == State::kMoving) {
    watchProgress(now);
  } else if (state_name_ == State::kAwaitingCloud && (now - arrived_).toSec() > cloud_timeout_s_) {
    ROS_WARN(
        "vantage_node: no cloud in %.1f s at viewpoint %lld (is the camera publishing on "
        "%s?): planning without it",
        cloud_timeout_s_, static_cast<long long>(goal_viewpoint_), cloud_sub_.getTopic().c_str());
    decide("cloud_timeout", std::nullopt);
  }
}

bool Node::watchTf(const ros::Time& now) {
  double age = -1;
  try {
    const ros::Time stamp =
        tf_.lookupTransform(map_frame_, robot_frame_, ros::Time(0)).header.stamp;
    age = stamp.isZero() ? 0 : (now - stamp).toSec();  // a static transform never ages
    tf_seen_ = true;
  } catch (const tf2::TransformException&) {
    age = std::numeric_limits<double>::infinity();
  }
  // Before the first transform the node waits for a pose (kWaitingForPose says so).
  if (!tf_seen_) return false;
  if (state_name_ == State::kPaused) {
    if (age > tf_timeout_s_) return true;
    // tf is back: the search goes on where it paused; the clocks of its timeouts skip the pause.
    const ros::Duration paused = now - paused_at_;
    goal_sent_ += paused;
    arrived_ = now;
    last_progress_ = now;
    ROS_INFO("vantage_node: tf from %s to %s is back after %.1f s: the search goes on",
             map_frame_.c_str(), robot_frame_.c_str(), paused.toSec());
    setState(paused_from_, "resumed after tf was missing for " +
                               std::to_string(static_cast<int>(std::lround(paused.toSec()))) +
                               " s");
    return false;
  }
  if (age <= tf_timeout_s_ || state_name_ == State::kWaitingForMoveBase) return false;
  paused_from_ = state_name_;
  paused_at_ = now;
  ++pauses_;
  char how_long[32] = "ever", why[192];
  if (std::isfinite(age)) std::snprintf(how_long, sizeof how_long, "%.1f s", age);
  std::snprintf(why, sizeof why, "no tf from %s to %s for %s (~tf_timeout %.1f s): paused",
                map_frame_.c_str(), robot_frame_.c_str(), how_long, tf_timeout_s_);
  ROS_WARN("vantage_node: %s", why);
  setState(State::kPaused, why);
  return true;
}

bool Node::watchMoveBase() {
  if (!move_base_) return false;
  // Debounced both ways: actionlib's connection flickers for a moment when a server comes back
  // under the name of the one that died (the dead one's links close late).
  const bool now_connected = move_base_->isServerConnected();
  const ros::WallTime wall = ros::WallTime::now();
  if (now_connected != move_base_seen_connected_) {
    move_base_seen_connected_ = now_connected;
    move_base_since_ = wall;
  }
  const bool settled = (wall - move_base_since_).toSec() >= 1.0;
  const bool connected = now_connected || !settled;  // gone only after a second without it
  if (state_name_ == State::kWaitingForMoveBase) {
    if (!(now_connected && settled)) return true;
    // Back: plan again from where the robot is now; the goal it lost is not a failed one.
    ROS_INFO("vantage_node: move_base's action server is back: planning again");
    setState(State::kWaitingForPose, "");
    decide("move_base_back", std::nullopt);
    return true;
  }
  if (connected || (state_name_ != State::kMoving && state_name_ != State::kReturningHome))
    return false;
  ++move_base_losses_;
  ++goal_seq_;  // what the lost goal reports, if anything, is stale
  ROS_WARN(
      "vantage_node: move_base's action server is gone with the goal to viewpoint %lld: "
      "waiting for it to come back",
      static_cast<long long>(goal_viewpoint_));
  setState(State::kWaitingForMoveBase, "move_base's action server is gone: waiting for it");
  return true;
}

void Node::watchProgress(const ros::Time& now) {
  if (progress_timeout_s_ <= 0 || !goal_pose_) return;
  const auto pose = robotPose();
  if (!pose) return;
  // Progress as explore_lite measures it: the distance to the goal shrinks (a turn on the spot
  // counts, at 0.5 m a radian).
  const double d = std::hypot(pose->x_m - goal_pose_->x_m, pose->y_m - goal_pose_->y_m) +
                   0.5 * std::abs(std::remainder(pose->yaw_rad - goal_pose_->yaw_rad, 2 * M_PI));
  if (last_progress_ < goal_sent_ || d < best_goal_distance_ - 0.05) {
    best_goal_distance_ = last_progress_ < goal_sent_ ? d : std::min(d, best_goal_distance_);
    last_progress_ = now;
    return;
  }
  if ((now - last_progress_).toSec() <= progress_timeout_s_) return;
  ++no_progress_;
  ROS_WARN(
      "vantage_node: no progress toward viewpoint %lld in %.0f s (~progress_timeout): "
      "cancelled and blacklisted",
      static_cast<long long>(goal_viewpoint_), progress_timeout_s_);
  move_base_->cancelGoal();
  goalFailed("no_progress");
}

void Node::setState(State s, const std::string& reason) {
  state_name_ = s;
  status_reason_ = reason;
  publishStatus();
}

void Node::finish(const std::string& reason) {
  end_reason_ = reason;
  last_decision_.clear();
  ++state_version_;
  saveState();
  ROS_INFO("vantage_node: search over: %s (%.1f%% of %.2f m2 seen in %d views)", reason.c_str(),
           100 * session_->coverage(), session_->search().totalAreaM2(), views_);
  if (return_home_ && move_base_ && home_) {
    sendGoal(poseInMap(*home_), State::kReturningHome);
    status_reason_ = reason;
    publishStatus();
    return;
  }
  setState(State::kEnded, reason);
}

bool Node::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (move_base_ && (state_name_ == State::kMoving || state_name_ == State::kReturningHome))
    move_base_->cancelGoal();
  ++goal_seq_;
  session_->reset();
  {
    std::lock_guard<std::mutex> lock(recognition_mutex_);  // nothing of the old search
    recognition_jobs_.clear();
    recognition_results_.clear();
  }
  home_.reset();
  applied_.clear();
  targets_ = json::array();
  last_decision_.clear();
  resume_pending_ = false;
  resumed_views_ = 0;
  latencies_ms_.clear();
  recognize_ms_.clear();
  found_ = false;
  views_ = goals_sent_ = goals_failed_ = decisions_ = 0;
  end_reason_.clear();
  started_ = ros::Time();
  publishExplored();
  ++state_version_;
  saveState();  // the saved search is the new, empty one
  setState(State::kWaitingForPose, "reset");
  res.success = true;
  res.message = "search reset: nothing explored, no blacklist";
  return true;
}

bool Node::onPlanOnce(vantage_ros::PlanOnce::Request& req, vantage_ros::PlanOnce::Response& res) {
  const auto pose = robotPose();
  if (!pose) {
    res.ok = false;
    res.message = "no robot pose: no transform from " + map_frame_ + " to " + robot_frame_;
    return true;
  }
  try {
    const Plan plan =
        req.policy.empty() ? session_->plan(*pose) : session_->plan(*pose, parsePolicy(req.policy));
    res.ok = true;
    res.done = plan.done();
    res.message = noneReasonText(plan.decision.why_none);
    res.viewpoint = plan.decision.viewpoint;
    res.view = poseInMap(plan.view);
    res.score = plan.decision.score;
    res.new_area_m2 = plan.decision.new_area_m2;
    res.time_s = plan.decision.time_s;
    res.path_length_m = plan.decision.path_m;
    res.path = pathInMap(plan, res.view.header);
    res.json = planJson(plan);
  } catch (const Error& e) {
    res.ok = false;
    res.message = e.what();
  }
  return true;
}

bool Node::onBlacklist(vantage_ros::Blacklist::Request& req,
                       vantage_ros::Blacklist::Response& res) {
  const int64_t v = req.viewpoint < 0 ? goal_viewpoint_ : req.viewpoint;
  if (v < 0) {
    res.ok = false;
    res.message = "there is no current goal";
    return true;
  }
  try {
    session_->blacklist(v);
  } catch (const Error& e) {
    res.ok = false;
    res.message = forNode(e);
    return true;
  }
  res.ok = true;
  res.message = "viewpoint " + std::to_string(v) + " blacklisted";
  if (v == goal_viewpoint_ && state_name_ == State::kMoving) {
    move_base_->cancelGoal();
    ++goal_seq_;
    decide("blacklist", std::nullopt);
  }
  return true;
}

}  // namespace vantage::ros_node
