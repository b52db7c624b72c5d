// vantage_node: the runtime on a ROS 1 robot. Clouds and tf in; the next best view out, as a
// move_base goal (actionlib) or only published; the potential map, strengths, explored cells and
// viewpoints for RViz; detections of the searched object; the search's status. A thin layer over
// the library (vantage/runtime, vantage/perception), so that a ROS 2 node can follow.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "vantage/core/error.h"
#include "vantage/core/npy.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/recognize_in_map.h"
#include "vantage/perception/segment.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/plan.h"
#include "vantage/runtime/robot_profile.h"
#include "vantage/runtime/session.h"
#include "vantage_ros/Blacklist.h"
#include "vantage_ros/DetectionArray.h"
#include "vantage_ros/PlanOnce.h"
#include "vantage_ros/Status.h"

namespace vantage::ros_node {

using MoveBase = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using json = nlohmann::json;

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

/// A cloud's x, y, z fields as a vantage cloud (organized when the message is).
/// @throws Error naming what is missing.
PointCloud fromMessage(const sensor_msgs::PointCloud2& m) {
  bool x = false, y = false, z = false;
  for (const auto& f : m.fields) {
    const bool f32 = f.datatype == sensor_msgs::PointField::FLOAT32;
    x |= f.name == "x" && f32;
    y |= f.name == "y" && f32;
    z |= f.name == "z" && f32;
  }
  if (!x || !y || !z) throw Error("the cloud has no float32 x, y and z fields");
  const size_t n = static_cast<size_t>(m.width) * m.height;
  if (m.data.size() < n * m.point_step) throw Error("the cloud's data is shorter than its size");
  PointCloud c;
  c.width = static_cast<int32_t>(m.width);
  c.height = static_cast<int32_t>(m.height);
  c.points.resize(n);
  sensor_msgs::PointCloud2ConstIterator<float> it(m, "x");
  for (size_t i = 0; i < n; ++i, ++it) c.points[i] = {it[0], it[1], it[2]};
  return c;
}

/// The number of nodes the master lists as subscribers of /rosout (0 when it cannot be asked).
size_t rosoutListeners() {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", request, response, payload, false)) return 0;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 2) return 0;
  XmlRpc::XmlRpcValue& subscriptions = payload[1];
  for (int i = 0; i < subscriptions.size(); ++i) {
    XmlRpc::XmlRpcValue& entry = subscriptions[i];
    if (entry.getType() == XmlRpc::XmlRpcValue::TypeArray && entry.size() == 2 &&
        std::string(entry[0]) == "/rosout")
      return static_cast<size_t>(entry[1].size());
  }
  return 0;
}

/// A library error in the node's spelling: the option fields it names become its parameters
/// ("region" → "~region"), as the command line shows its flags.
std::string forNode(const std::exception& e) {
  std::string m = e.what();
  if (const auto* v = dynamic_cast<const Error*>(&e))
    for (const std::string& field : v->options()) {
      const std::string param = field == "robot_profile" ? "robot" : field;
      if (const size_t at = m.find(field); at != std::string::npos)
        m.replace(at, field.size(), "~" + param);
    }
  return printable(m, 4000);
}

class Node {
 public:
  Node() : pnh_("~"), listener_(tf_) {}

  /// @return false when the node cannot run (the reason was logged as FATAL, one line).
  bool start() {
    const std::string bundle_path = pnh_.param<std::string>("bundle", "");
    policy_name_ = pnh_.param<std::string>("policy", "viewpoint_time");
    object_ = pnh_.param<std::string>("object", "");
    const std::string models = pnh_.param<std::string>("models", "");
    map_frame_ = pnh_.param<std::string>("map_frame", "map");
    robot_frame_ = pnh_.param<std::string>("robot_frame", "base_link");
    mode_ = pnh_.param<std::string>("mode", "move_base");
    return_home_ = pnh_.param("return_home", false);
    goal_timeout_s_ = pnh_.param("goal_timeout", 120.0);
    cloud_timeout_s_ = pnh_.param("cloud_timeout", 5.0);
    tf_timeout_s_ = pnh_.param("tf_timeout", 0.2);
    xy_tolerance_m_ = pnh_.param("xy_goal_tolerance", 0.25);
    yaw_tolerance_rad_ = pnh_.param("yaw_goal_tolerance", 0.2);
    k_ = pnh_.param("k", 0);
    try {
      SessionOptions so = sessionParams();
      if (bundle_path.empty())
        throw Error("~bundle is not set: give the bake bundle folder (vantage bake ... -o DIR)");
      if (mode_ != "move_base" && mode_ != "publish_only")
        throw Error("~mode '" + mode_ + "': expected move_base or publish_only");
      so.policy = parsePolicy(policy_name_);
      bundle_ = std::make_unique<Bundle>(Bundle::load(bundle_path));
      warnIfOtherRobot();
      observer_ = std::make_unique<CloudObserver>(*bundle_);
      session_ = std::make_unique<SearchSession>(*bundle_, so);
      session_->setRegion(regionParam());
      session_->setCameraTilt(pnh_.param("camera_tilt_deg", 0.0) * M_PI / 180.0);
      if (!object_.empty()) {
        if (models.empty())
          throw Error("~object " + object_ + " needs ~models (a model store: vantage train)");
        store_ = std::make_unique<ModelStore>(ModelStore::load(models));
        if (store_->classIndex(object_) < 0)
          throw Error("~object " + object_ + " is not a class of the model store " + models);
      }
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
    if (mode_ == "move_base")
      move_base_ = std::make_unique<MoveBase>(
          nh_, pnh_.param<std::string>("move_base_action", "move_base"), false);
    publishMaps();
    publishExplored();
    timer_ = nh_.createTimer(ros::Duration(0.1), &Node::onTimer, this);
    ROS_INFO(
        "vantage_node: bundle %s (%lld viewpoints, %lld container cells, %.2f m2), policy %s,"
        " mode %s%s",
        bundle_path.c_str(), static_cast<long long>(bundle_->viewpoints()),
        static_cast<long long>(bundle_->cells()), session_->search().totalAreaM2(),
        policy_name_.c_str(), mode_.c_str(),
        object_.empty() ? "" : (", looking for " + object_).c_str());
    return true;
  }

 private:
  /// The search's parameters (the library validates them: SessionOptions::isValid). ~robot, a
  /// robot profile (maps/robots NAME or a file), gives the speeds, tilt speed and dwell; each of
  /// ~v_lin_mps, ~omega_radps, ~t_dwell_s, ~tilt_radps set overrides its value.
  /// @throws Error for a profile that cannot be read.
  SessionOptions sessionParams() {
    SessionOptions so;
    so.give_up_after = pnh_.param("give_up_after", 3);
    RobotOptions& robot = so.robot;
    if (const std::string name = pnh_.param<std::string>("robot", ""); !name.empty()) {
      const RobotProfile profile = loadRobotProfile(name);
      robot = profile.motion;
      robot_name_ = profile.name;
    }
    robot.v_lin_mps = pnh_.param("v_lin_mps", robot.v_lin_mps);
    robot.omega_radps = pnh_.param("omega_radps", robot.omega_radps);
    robot.t_dwell_s = pnh_.param("t_dwell_s", robot.t_dwell_s);
    robot.tilt_radps = pnh_.param("tilt_radps", robot.tilt_radps);
    return so;
  }

  /// The node's latched topics, its cloud subscription and its services.
  void advertise() {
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
    cloud_sub_ = nh_.subscribe("cloud", 2, &Node::onCloud, this);
    reset_srv_ = pnh_.advertiseService("reset", &Node::onReset, this);
    plan_srv_ = pnh_.advertiseService("plan_once", &Node::onPlanOnce, this);
    blacklist_srv_ = pnh_.advertiseService("blacklist", &Node::onBlacklist, this);
  }

  /// A bundle baked for another robot than ~robot: its views assume that robot's camera.
  void warnIfOtherRobot() const {
    const std::string& baked = bundle_->manifest.robot;
    if (robot_name_.empty() || baked == robot_name_) return;
    const std::string how = baked.empty() ? "without a robot profile" : "for robot '" + baked + "'";
    ROS_WARN(
        "vantage_node: %s was baked %s; ~robot %s sets only the speeds and dwell here (bake with "
        "--robot for its camera)",
        bundle_->dir.string().c_str(), how.c_str(), robot_name_.c_str());
  }

  /// ~region: [[x, y], ...] (metres, at least 3 corners), or none; a malformed one is an error.
  std::vector<std::array<double, 2>> regionParam() const {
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
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() != 2)
        throw Error(expected);
      region.push_back({number(v[i][0]), number(v[i][1])});
    }
    return region;
  }

  enum class State { kWaitingForPose, kMoving, kAwaitingCloud, kPublished, kReturningHome, kEnded };
  static const char* stateName(State s) {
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
    }
    return "";
  }

  /// The robot's pose on the map at `stamp` (0: the latest); throws tf2::TransformException.
  Pose2 robotPoseAt(const ros::Time& stamp) const {
    const Eigen::Isometry3d T =
        toEigen(tf_.lookupTransform(map_frame_, robot_frame_, stamp).transform);
    const Eigen::Vector3d x = T.linear().col(0);
    return Pose2{T.translation().x(), T.translation().y(), std::atan2(x.y(), x.x())};
  }

  std::optional<Pose2> robotPose() {
    try {
      return robotPoseAt(ros::Time(0));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5, "vantage_node: no robot pose (%s -> %s): %s", map_frame_.c_str(),
                        robot_frame_.c_str(), e.what());
      return std::nullopt;
    }
  }

  void onTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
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
    } else if (state_name_ == State::kAwaitingCloud &&
               (now - arrived_).toSec() > cloud_timeout_s_) {
      ROS_WARN(
          "vantage_node: no cloud in %.1f s at viewpoint %lld (is the camera publishing on "
          "%s?): planning without it",
          cloud_timeout_s_, static_cast<long long>(goal_viewpoint_), cloud_sub_.getTopic().c_str());
      decide("cloud_timeout", std::nullopt);
    }
    if ((now - last_status_).toSec() > 1.0) publishStatus();
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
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

  /// Whether the robot stood at the current goal (within move_base's tolerances) at `stamp`:
  /// a frame taken there shows the view even when it was stamped before move_base said so.
  bool atGoal(const ros::Time& stamp) {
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

  void checkCameraHeight(const Eigen::Isometry3d& T) {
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

  void recognise(const PointCloud& cloud, const Eigen::Isometry3d& T, const ros::Time& stamp) {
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

  /// Plans from the robot's pose and acts on it (goal or publish); the search ends when nothing
  /// reachable adds area.
  void decide(const std::string& trigger, std::optional<ros::WallTime> received) {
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
                    {"plan", planToJson(plan)}}
                   .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    decision_pub_.publish(rec);
    publishViewpoints(plan);
    if (mode_ == "publish_only") {
      setState(State::kPublished, "");
      return;
    }
    sendGoal(view, State::kMoving);
  }

  /// A pose on the floor of the map frame, stamped now.
  geometry_msgs::PoseStamped poseInMap(const Pose2& pose) const {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ros::Time::now();
    p.header.frame_id = map_frame_;
    p.pose.position.x = pose.x_m;
    p.pose.position.y = pose.y_m;
    p.pose.orientation = yawQuaternion(pose.yaw_rad);
    return p;
  }

  static nav_msgs::Path pathInMap(const Plan& plan, const std_msgs::Header& header) {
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

  void sendGoal(const geometry_msgs::PoseStamped& target, State next) {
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

  void onGoalDone(int64_t seq, const actionlib::SimpleClientGoalState& s) {
    if (seq != goal_seq_) return;  // an older goal, replaced or cancelled by us
    if (state_name_ == State::kReturningHome) {
      setState(State::kEnded,
               end_reason_ + (s == actionlib::SimpleClientGoalState::SUCCEEDED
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

  void goalFailed(const std::string& why) {
    ++goals_failed_;
    if (goal_viewpoint_ >= 0) session_->blacklist(goal_viewpoint_);
    ++goal_seq_;  // whatever the cancelled goal reports later is stale
    decide("goal_" + why, std::nullopt);
  }

  void finish(const std::string& reason) {
    end_reason_ = reason;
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

  void setState(State s, const std::string& reason) {
    state_name_ = s;
    status_reason_ = reason;
    publishStatus();
  }

  void publishStatus() {
    last_status_ = ros::Time::now();
    vantage_ros::Status st;
    st.header.stamp = last_status_;
    st.header.frame_id = map_frame_;
    st.state = stateName(state_name_);
    st.reason = status_reason_;
    st.policy = policy_name_;
    st.object = object_;
    st.found = found_;
    st.coverage = session_->coverage();
    st.explored_m2 = session_->search().prevAreaM2();
    st.total_m2 = session_->search().totalAreaM2();
    st.views = views_;
    st.goals_sent = goals_sent_;
    st.goals_failed = goals_failed_;
    st.blacklist = session_->failed();
    st.clouds_received = clouds_received_;
    st.clouds_dropped = clouds_dropped_;
    st.elapsed_s = started_.isZero() ? 0 : (last_status_ - started_).toSec();
    st.latency_p50_ms = percentile(latencies_ms_, 0.5);
    st.latency_p99_ms = percentile(latencies_ms_, 0.99);
    st.recognition_p50_ms = percentile(recognize_ms_, 0.5);
    st.recognition_p99_ms = percentile(recognize_ms_, 0.99);
    st.decisions = decisions_;
    status_pub_.publish(st);
  }

  void publishMaps() {
    const Bundle& b = *bundle_;
    nav_msgs::OccupancyGrid g;
    g.header.stamp = ros::Time::now();
    g.header.frame_id = map_frame_;
    const auto& p = b.potential;
    g.info.resolution = static_cast<float>(p.resolution_m);
    g.info.width = static_cast<uint32_t>(p.width);
    g.info.height = static_cast<uint32_t>(p.height);
    g.info.origin.position.x = p.origin_x_m;
    g.info.origin.position.y = p.origin_y_m;
    g.info.origin.orientation.w = 1;
    g.data.resize(p.cells.size());
    for (size_t i = 0; i < p.cells.size(); ++i)
      g.data[i] = p.cells[i] == OccupancyGrid2D::Cell::kFree       ? 0
                  : p.cells[i] == OccupancyGrid2D::Cell::kOccupied ? 100
                                                                   : -1;
    // Container cells (where objects may be) at 50: grey between free and occupied.
    const float* t = b.targets.as<float>();
    for (int64_t c = 0; c < b.cells(); ++c) {
      const int ix = static_cast<int>(std::floor((t[4 * c] - p.origin_x_m) / p.resolution_m));
      const int iy = static_cast<int>(std::floor((t[4 * c + 1] - p.origin_y_m) / p.resolution_m));
      if (ix >= 0 && iy >= 0 && ix < p.width && iy < p.height)
        g.data[static_cast<size_t>(iy) * p.width + ix] = 50;
    }
    potential_pub_.publish(g);

    // The fused strength (best orientation) over the viewpoint grid, 0–100 of its maximum;
    // -1 where there is no viewpoint.
    try {
      const MappedNpy fused(b.dir / bundle::files::kStrengthFused, "<f4");
      if (fused.count() != static_cast<int64_t>(b.grid_width) * b.grid_height)
        throw Error("strength_fused.npy is not the viewpoint grid's size");
      nav_msgs::OccupancyGrid s;
      s.header = g.header;
      s.info.resolution = static_cast<float>(b.stride_m);
      s.info.width = static_cast<uint32_t>(b.grid_width);
      s.info.height = static_cast<uint32_t>(b.grid_height);
      s.info.origin.position.x = b.origin_x_m;
      s.info.origin.position.y = b.origin_y_m;
      s.info.origin.orientation.w = 1;
      const float* f = fused.as<float>();
      const float top = std::max(1e-12f, *std::max_element(f, f + fused.count()));
      s.data.resize(static_cast<size_t>(fused.count()));
      for (int64_t i = 0; i < fused.count(); ++i)
        s.data[static_cast<size_t>(i)] =
            b.position_of_cell[static_cast<size_t>(i)] < 0
                ? -1
                : static_cast<int8_t>(std::lround(100.0 * std::max(0.0f, f[i]) / top));
      strength_pub_.publish(s);
    } catch (const Error& e) {
      ROS_WARN("vantage_node: no ~strength: %s", e.what());
    }
  }

  void publishExplored() {
    const Bundle& b = *bundle_;
    visualization_msgs::MarkerArray a;
    const float* t = b.targets.as<float>();
    for (int seen = 0; seen < 2; ++seen) {
      visualization_msgs::Marker m;
      m.header.frame_id = map_frame_;
      m.header.stamp = ros::Time::now();
      m.ns = seen ? "explored" : "unexplored";
      m.id = seen;
      m.type = visualization_msgs::Marker::CUBE_LIST;
      m.pose.orientation.w = 1;
      m.scale.x = m.scale.y = b.resolution_m;
      m.scale.z = 0.01;
      m.color.a = 0.8f;
      m.color.g = seen ? 0.8f : 0.3f;
      m.color.r = seen ? 0.1f : 0.6f;
      m.color.b = seen ? 0.1f : 0.6f;
      for (int64_t c = 0; c < b.cells(); ++c)
        if (session_->search().explored(c) == (seen != 0)) {
          geometry_msgs::Point p;
          p.x = t[4 * c];
          p.y = t[4 * c + 1];
          p.z = t[4 * c + 2];
          m.points.push_back(p);
        }
      if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
      a.markers.push_back(m);
    }
    explored_pub_.publish(a);
  }

  void publishViewpoints(const Plan& plan) {
    const Bundle& b = *bundle_;
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker base;
    base.header.frame_id = map_frame_;
    base.header.stamp = ros::Time::now();
    base.pose.orientation.w = 1;
    base.color.a = 1;
    // Every viewpoint position, once.
    if (!positions_published_) {
      visualization_msgs::Marker m = base;
      m.ns = "positions";
      m.type = visualization_msgs::Marker::POINTS;
      m.scale.x = m.scale.y = 0.03;
      m.color.b = 1;
      m.color.a = 0.5f;
      for (const auto& xy : b.positions) {
        geometry_msgs::Point p;
        p.x = xy[0];
        p.y = xy[1];
        m.points.push_back(p);
      }
      a.markers.push_back(m);
      positions_published_ = true;
    }
    // The chosen view and the blacklisted ones as arrows at the camera's height.
    auto arrow = [&](int id, int64_t v, float r, float g) {
      visualization_msgs::Marker m = base;
      m.ns = id == 0 ? "next_view" : "blacklisted";
      m.id = id;
      m.type = visualization_msgs::Marker::ARROW;
      const Pose2 view = b.viewPose(v);
      m.pose.position.x = view.x_m;
      m.pose.position.y = view.y_m;
      m.pose.position.z = b.manifest.camera.floor_height_m + b.manifest.camera.height_m;
      m.pose.orientation = yawQuaternion(view.yaw_rad);
      m.scale.x = 0.4;
      m.scale.y = m.scale.z = 0.06;
      m.color.r = r;
      m.color.g = g;
      a.markers.push_back(m);
    };
    arrow(0, plan.decision.viewpoint, 0.1f, 0.9f);
    const std::vector<int64_t>& failed = session_->failed();
    for (size_t i = 0; i < failed.size(); ++i)
      arrow(static_cast<int>(i) + 1, failed[i], 0.9f, 0.1f);
    viewpoints_pub_.publish(a);
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    if (move_base_ && (state_name_ == State::kMoving || state_name_ == State::kReturningHome))
      move_base_->cancelGoal();
    ++goal_seq_;
    session_->reset();
    home_.reset();
    applied_.clear();
    latencies_ms_.clear();
    recognize_ms_.clear();
    found_ = false;
    views_ = goals_sent_ = goals_failed_ = decisions_ = 0;
    end_reason_.clear();
    started_ = ros::Time();
    publishExplored();
    setState(State::kWaitingForPose, "reset");
    res.success = true;
    res.message = "search reset: nothing explored, no blacklist";
    return true;
  }

  bool onPlanOnce(vantage_ros::PlanOnce::Request& req, vantage_ros::PlanOnce::Response& res) {
    const auto pose = robotPose();
    if (!pose) {
      res.ok = false;
      res.message = "no robot pose: no transform from " + map_frame_ + " to " + robot_frame_;
      return true;
    }
    try {
      const Plan plan = req.policy.empty() ? session_->plan(*pose)
                                           : session_->plan(*pose, parsePolicy(req.policy));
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

  bool onBlacklist(vantage_ros::Blacklist::Request& req, vantage_ros::Blacklist::Response& res) {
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

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::unique_ptr<MoveBase> move_base_;
  ros::Publisher next_tilt_pub_;
  ros::Publisher potential_pub_, strength_pub_, explored_pub_, viewpoints_pub_, next_view_pub_,
      path_pub_, detections_pub_, status_pub_, decision_pub_;
  ros::Subscriber cloud_sub_;
  ros::ServiceServer reset_srv_, plan_srv_, blacklist_srv_;
  ros::Timer timer_;

  std::string policy_name_, object_, map_frame_, robot_frame_, mode_, robot_name_;
  bool return_home_ = false;
  double goal_timeout_s_ = 120, cloud_timeout_s_ = 5, tf_timeout_s_ = 0.2;
  double xy_tolerance_m_ = 0.25, yaw_tolerance_rad_ = 0.2;
  int k_ = 0;

  std::unique_ptr<Bundle> bundle_;
  std::unique_ptr<CloudObserver> observer_;
  std::unique_ptr<SearchSession> session_;
  std::unique_ptr<ModelStore> store_;

  State state_name_ = State::kWaitingForPose;
  std::string status_reason_, end_reason_;
  std::string failed_goal_;  ///< set by the done callback, handled by the timer
  std::optional<Pose2> home_, goal_pose_;
  ros::Time started_, goal_sent_, arrived_, last_status_;
  int64_t goal_viewpoint_ = -1, goal_seq_ = 0;
  double observe_ms_ = 0;
  std::vector<double> recognize_ms_;  ///< per recognised cloud, after its decision
  std::vector<ros::Time> applied_;
  std::vector<double> latencies_ms_;
  bool found_ = false, camera_checked_ = false, positions_published_ = false;
  int views_ = 0, goals_sent_ = 0, goals_failed_ = 0, decisions_ = 0;
  int clouds_received_ = 0, clouds_dropped_ = 0;
};

}  // namespace vantage::ros_node

int main(int argc, char** argv) {
  ros::init(argc, argv, "vantage");
  vantage::ros_node::Node node;
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
