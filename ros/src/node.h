#pragma once
// vantage_node (node.h, node*.cpp, main.cpp): the runtime on a ROS 1 robot. Clouds and tf in; the
// next best view out, as a move_base goal (actionlib) or only published; the potential map,
// strengths, explored cells and viewpoints for RViz; detections of the searched object; the
// search's status. A thin layer over the library (vantage/runtime, vantage/perception), so that a
// ROS 2 node can follow.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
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
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "vantage/core/error.h"
#include "vantage/core/npy.h"
#include "vantage/perception/observe.h"
#include "vantage/perception/pcd.h"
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

geometry_msgs::Quaternion yawQuaternion(double yaw);

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t);

double percentile(std::vector<double> v, double q);

/// A cloud's x, y, z fields as a vantage cloud (organized when the message is).
/// @throws Error naming what is missing.
PointCloud fromMessage(const sensor_msgs::PointCloud2& m);

/// The number of nodes the master lists as subscribers of /rosout (0 when it cannot be asked).
size_t rosoutListeners();

/// A library error in the node's spelling: the option fields it names become its parameters
/// ("region" → "~region"), as the command line shows its flags.
std::string forNode(const std::exception& e);

/// The last `n` values of a series (latencies, recognition times): percentiles over hours of
/// clouds without the memory growing.
class Recent {
 public:
  explicit Recent(size_t n = 4096) : n_(n) {}
  void push(double v) {
    if (v_.size() == n_) v_.pop_front();
    v_.push_back(v);
  }
  void clear() { v_.clear(); }
  double percentile(double q) const { return ros_node::percentile({v_.begin(), v_.end()}, q); }

 private:
  size_t n_;
  std::deque<double> v_;
};

/// A cloud for recognition, on the worker thread: recognition (200-500 ms on a Kinect frame)
/// never holds up the clouds, the timers and the decisions.
struct RecognitionJob {
  PointCloud cloud;
  Eigen::Isometry3d T;
  ros::Time stamp;
  bool view = false;  ///< a view's cloud: never dropped for a newer one
};

class Node {
 public:
  Node() : pnh_("~"), listener_(tf_) {}
  ~Node();

  /// @return false when the node cannot run (the reason was logged as FATAL, one line).
  bool start();

 private:
  /// The search's parameters (the library validates them: SessionOptions::isValid). ~robot, a
  /// robot profile (maps/robots NAME or a file), gives the speeds, tilt speed and dwell; each of
  /// ~v_lin_mps, ~omega_radps, ~t_dwell_s, ~tilt_radps set overrides its value.
  /// @throws Error for a profile that cannot be read.
  SessionOptions sessionParams();
  /// The number parameter ~name (an int or a double; `fallback` when unset), in (lo, hi].
  /// @throws Error naming ~name, what it holds and its range.
  double numberParam(const std::string& name, double fallback, double lo, double hi,
                     const std::string& unit) const;

  /// The node's latched topics, its cloud subscription and its services.
  void advertise();

  /// A bundle baked for another robot than ~robot: its views assume that robot's camera.
  void warnIfOtherRobot() const;

  /// ~region: [[x, y], ...] (metres, at least 3 corners), or none; a malformed one is an error.
  std::vector<std::array<double, 2>> regionParam() const;

  enum class State {
    kWaitingForPose,
    kMoving,
    kAwaitingCloud,
    kPublished,
    kReturningHome,
    kEnded,
    kPaused,             ///< tf from the map to the robot is older than ~tf_timeout
    kWaitingForMoveBase  ///< move_base's action server is gone
  };
  static const char* stateName(State s);

  /// The robot's pose on the map at `stamp` (0: the latest); throws tf2::TransformException.
  Pose2 robotPoseAt(const ros::Time& stamp) const;

  std::optional<Pose2> robotPose();

  void onTimer(const ros::TimerEvent&);

  /// On the cloud thread: keeps only the newest cloud (an older one not yet used is dropped and
  /// counted, with its age).
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg);
  /// On the main thread: the newest cloud, unless it is older than ~max_cloud_age.
  void takeCloud(const ros::TimerEvent&);
  void useCloud(const sensor_msgs::PointCloud2ConstPtr& msg, ros::WallTime received);
  /// Counts a cloud not used (its age, when known: < 0 when not).
  void dropCloud(double age_s);

  /// The recognition worker's loop, and what it found, handled on the main thread.
  void recognitionLoop();
  void queueRecognition(RecognitionJob job);
  void handleRecognitions();
  /// ~save_clusters: each cluster recognition segmented, as a PCD in the camera frame (its
  /// VIEWPOINT the camera's pose in the map), with a line in DIR/clusters.csv: captures a user can
  /// train on. At most ~save_clusters_max files. On the worker thread.
  void saveClusters(const RecognitionJob& job, const MapRecognition& r);

  /// Faults the timer watches: tf gone stale (pause and resume), move_base's server gone
  /// (wait, then replan), a goal the robot makes no progress toward (blacklist, replan).
  /// @return true when the timer should do nothing else this tick.
  bool watchTf(const ros::Time& now);
  bool watchMoveBase();
  void watchProgress(const ros::Time& now);

  /// The search so far, written atomically to ~state_file after every view and decision, and
  /// read at start: a node killed or rebooted mid-search goes on where it was.
  nlohmann::json stateRecord() const;
  void saveState();
  /// Restores ~state_file when it is of this bundle, store and object; sets another one aside.
  /// @throws Error when ~state_file names a file that is not a vantage node state.
  void resumeFromState();
  /// The decision in flight when the node stopped, sent again on resume (no goal lost).
  void resendGoal();

  /// Whether the robot stood at the current goal (within move_base's tolerances) at `stamp`:
  /// a frame taken there shows the view even when it was stamped before move_base said so.
  bool atGoal(const ros::Time& stamp);

  void checkCameraHeight(const Eigen::Isometry3d& T);

  void recognised(const MapRecognition& r, const ros::Time& stamp);

  /// Plans from the robot's pose and acts on it (goal or publish); the search ends when nothing
  /// reachable adds area.
  void decide(const std::string& trigger, std::optional<ros::WallTime> received);

  /// A pose on the floor of the map frame, stamped now.
  geometry_msgs::PoseStamped poseInMap(const Pose2& pose) const;

  static nav_msgs::Path pathInMap(const Plan& plan, const std_msgs::Header& header);

  void sendGoal(const geometry_msgs::PoseStamped& target, State next);
  void publishDecision(const std::string& record);

  void onGoalDone(int64_t seq, const actionlib::SimpleClientGoalState& s);

  void goalFailed(const std::string& why);

  void finish(const std::string& reason);

  void setState(State s, const std::string& reason);

  void publishStatus();

  void publishMaps();

  void publishExplored();

  void publishViewpoints(const Plan& plan);

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);

  bool onPlanOnce(vantage_ros::PlanOnce::Request& req, vantage_ros::PlanOnce::Response& res);

  bool onBlacklist(vantage_ros::Blacklist::Request& req, vantage_ros::Blacklist::Response& res);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::unique_ptr<MoveBase> move_base_;
  ros::Publisher next_tilt_pub_;
  ros::Publisher potential_pub_, strength_pub_, explored_pub_, viewpoints_pub_, next_view_pub_,
      path_pub_, detections_pub_, status_pub_, decision_pub_;
  ros::Subscriber cloud_sub_;
  ros::ServiceServer reset_srv_, plan_srv_, blacklist_srv_;
  ros::Timer timer_, cloud_timer_;
  // Clouds arrive on their own queue and thread; the main thread takes the newest.
  ros::CallbackQueue cloud_queue_;
  std::unique_ptr<ros::AsyncSpinner> cloud_spinner_;
  std::mutex cloud_mutex_;
  sensor_msgs::PointCloud2ConstPtr pending_cloud_;
  ros::WallTime pending_received_;
  // Recognition's worker thread, its jobs (newest first kept) and results.
  std::thread recognition_thread_;
  std::mutex recognition_mutex_;
  std::condition_variable recognition_cv_;
  std::deque<RecognitionJob> recognition_jobs_;
  std::deque<std::pair<MapRecognition, ros::Time>> recognition_results_;
  std::deque<double> recognition_times_ms_;
  bool stopping_ = false;

  std::string policy_name_, object_, map_frame_, robot_frame_, mode_, robot_name_;
  bool return_home_ = false;
  double goal_timeout_s_ = 120, cloud_timeout_s_ = 5, tf_timeout_s_ = 1.0;
  double max_cloud_age_s_ = 1.0, progress_timeout_s_ = 30;
  std::filesystem::path state_file_, save_clusters_;
  int save_clusters_max_ = 10000, clusters_saved_ = 0;
  std::string store_identity_;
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
  Recent recognize_ms_;  ///< per recognised cloud, on the worker
  /// Clouds that changed the search since the last decision (each decision lists them).
  std::vector<ros::Time> applied_;
  Recent latencies_ms_;
  bool found_ = false, camera_checked_ = false, positions_published_ = false;
  int views_ = 0, goals_sent_ = 0, goals_failed_ = 0, decisions_ = 0, resumed_views_ = 0;
  int clouds_received_ = 0, clouds_dropped_ = 0, clouds_superseded_ = 0, clouds_stale_ = 0;
  int recognitions_skipped_ = 0, pauses_ = 0, move_base_losses_ = 0, no_progress_ = 0;
  double max_dropped_age_s_ = 0, last_cloud_age_s_ = -1;
  nlohmann::json targets_ = nlohmann::json::array();  ///< detections of the object so far
  std::string last_decision_;  ///< the record of the goal in flight ("" when none)
  int64_t state_version_ = 1, saved_version_ = 0;
  bool resume_pending_ = false, tf_seen_ = false;
  bool move_base_seen_connected_ = true;
  ros::WallTime move_base_since_;  ///< restored: the first pose resends the goal or replans  ///<
                                   ///< saveState writes when they differ
  // Faults: what the robot was doing when paused; progress toward the goal.
  State paused_from_ = State::kWaitingForPose;
  ros::Time paused_at_, last_progress_;
  double best_goal_distance_ = 0;
};

}  // namespace vantage::ros_node
