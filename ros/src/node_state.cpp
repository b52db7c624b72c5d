// vantage_node: the search's state on disk (~state_file), so that a node killed, or a robot
// rebooted, mid-search goes on where it was: no view taken again, no explored cell lost, the goal
// in flight sent again.
#include <ctime>

#include "node.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"

namespace vantage::ros_node {
namespace {

constexpr const char* kStateFormat = "vantage-node-state";

json poseJson(const std::optional<Pose2>& p) {
  if (!p) return nullptr;
  return {p->x_m, p->y_m, p->yaw_rad};
}

/// A pose [x, y, yaw] of finite numbers, or none (null). @throws json's errors (caught by the
/// reader) or Error.
std::optional<Pose2> poseFrom(const json& j) {
  if (j.is_null()) return std::nullopt;
  const auto v = j.get<std::array<double, 3>>();
  for (const double x : v)
    if (!std::isfinite(x)) throw Error("a pose that is not finite");
  return Pose2{v[0], v[1], v[2]};
}

/// The stamps [[sec, nsec], ...] of ros::Time.
json stampsJson(const std::vector<ros::Time>& stamps) {
  json a = json::array();
  for (const auto& t : stamps) a.push_back({t.sec, t.nsec});
  return a;
}

/// The state file put aside (renamed beside itself, never removed): it is of another search.
std::filesystem::path setAside(const std::filesystem::path& file) {
  char when[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y%m%d-%H%M%S", std::gmtime(&now));
  std::filesystem::path aside = file;
  aside += std::string(".set-aside-") + when;
  std::error_code ec;
  std::filesystem::rename(file, aside, ec);
  if (ec)
    throw Error("~state_file " + file.string() + " cannot be set aside as " + aside.string() +
                " (" + ec.message() + "): move it away, or set ~reset");
  return aside;
}

}  // namespace

json Node::stateRecord() const {
  json goal = nullptr;
  if (!last_decision_.empty() && goal_viewpoint_ >= 0)
    goal = {{"viewpoint", goal_viewpoint_},
            {"pose", poseJson(goal_pose_)},
            {"decision", last_decision_}};
  return {{"format", kStateFormat},
          {"version", 1},
          {"written_unix_s", ros::WallTime::now().toSec()},
          {"bundle", bundle_->dir.string()},
          {"model_store_manifest_sha256", store_identity_},
          {"object", object_},
          {"policy", policy_name_},
          {"session", json::parse(session_->state().toJson())},
          {"views", views_},
          {"goals_sent", goals_sent_},
          {"goals_failed", goals_failed_},
          {"decisions", decisions_},
          {"found", found_},
          {"targets", targets_},
          {"home", poseJson(home_)},
          {"goal", goal},
          {"applied_clouds", stampsJson(applied_)},
          {"elapsed_s", started_.isZero() ? 0.0 : (ros::Time::now() - started_).toSec()},
          {"ended", end_reason_}};
}

void Node::saveState() {
  if (state_file_.empty() || state_version_ == saved_version_) return;
  try {
    const std::string text =
        stateRecord().dump(1, ' ', false, nlohmann::json::error_handler_t::replace);
    std::error_code ec;
    std::filesystem::create_directories(state_file_.parent_path(), ec);
    if (ec) throw Error("its folder cannot be made (" + ec.message() + ")");
    writeAtomically(
        state_file_,
        [&](const std::filesystem::path& tmp) {
          std::ofstream out(tmp, std::ios::binary);
          out << text << '\n';
          finishWrite(out, tmp);
        },
        /*overwrite=*/true);
    saved_version_ = state_version_;
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(10,
                      "vantage_node: the search's state could not be saved to ~state_file %s: %s",
                      state_file_.c_str(), e.what());
  }
}

void Node::resumeFromState() {
  std::error_code ec;
  if (state_file_.empty() || !std::filesystem::exists(state_file_, ec)) return;
  const std::string name = "~state_file " + state_file_.string();
  // The explored cells and misses are at most a few numbers per container cell.
  const uint64_t limit = (64ull << 20) + 64ull * static_cast<uint64_t>(bundle_->cells());
  json j;
  try {
    j = json::parse(readSmallFile(state_file_, limit, "node state"));
  } catch (const nlohmann::json::exception&) {
  }
  if (!j.is_object() || j.value("format", "") != kStateFormat)
    throw Error(name +
                " exists and is not a vantage node state, so it is neither used nor replaced: "
                "name another file (or remove it)");
  auto removeOurs = [&] {
    std::error_code ec;
    std::filesystem::remove(state_file_, ec);
    if (ec)
      throw Error(name + " cannot be removed (" + ec.message() +
                  "): make its folder writable, or name another ~state_file");
  };
  if (pnh_.param("reset", false)) {
    removeOurs();
    ROS_INFO("vantage_node: ~reset: the saved search in %s cleared; a new search starts",
             state_file_.c_str());
    return;
  }

  if (j.contains("ended") && j["ended"].is_string() && !j["ended"].get<std::string>().empty()) {
    removeOurs();  // ours, and finished: nothing to resume
    ROS_INFO("vantage_node: the search saved in %s had ended: a new search starts",
             state_file_.c_str());
    return;
  }
  std::string why;
  try {
    if (j.value("version", 0) != 1)
      why = "of state version " + j["version"].dump() + " (this node reads 1)";
    else if (j.at("session").value("bundle_manifest_sha256", "") != bundleIdentity(*bundle_))
      why = "of another bundle than " + bundle_->dir.string();
    else if (j.value("model_store_manifest_sha256", "") != store_identity_)
      why = "of another model store";
    else if (j.value("object", "") != object_)
      why = "of a search for '" + printable(j.value("object", ""), 60) + "', not '" + object_ + "'";
  } catch (const nlohmann::json::exception&) {
    why = "not readable";
  }
  if (why.empty()) {
    try {
      SessionState st = SessionState::fromJson(j.at("session").dump());
      if (st.region != session_->region())
        ROS_WARN("vantage_node: ~region differs from the saved search's: this run's is used");
      st.region = session_->region();
      session_->restore(st);
      views_ = j.at("views").get<int>();
      goals_sent_ = j.at("goals_sent").get<int>();
      goals_failed_ = j.at("goals_failed").get<int>();
      decisions_ = j.at("decisions").get<int>();
      found_ = j.at("found").get<bool>();
      targets_ = j.at("targets");
      if (!targets_.is_array()) throw Error("targets is not a list");
      home_ = poseFrom(j.at("home"));
      if (const json& g = j.at("goal"); !g.is_null()) {
        goal_viewpoint_ = g.at("viewpoint").get<int64_t>();
        if (goal_viewpoint_ < 0 || goal_viewpoint_ >= bundle_->viewpoints())
          throw Error("a goal that is not a viewpoint of the bundle");
        goal_pose_ = poseFrom(g.at("pose"));
        last_decision_ = g.at("decision").get<std::string>();
        if (!goal_pose_ || !json::accept(last_decision_)) throw Error("a goal without its pose");
      }
      for (const auto& t : j.at("applied_clouds"))
        applied_.emplace_back(t.at(0).get<uint32_t>(), t.at(1).get<uint32_t>());
      const double elapsed = j.at("elapsed_s").get<double>();
      if (std::isfinite(elapsed) && elapsed > 0 && elapsed < 1e7)
        started_ = ros::Time::now() - ros::Duration(elapsed);
      resumed_views_ = static_cast<int>(session_->views().size());
      resume_pending_ = true;
      saved_version_ = state_version_;
      ROS_INFO(
          "vantage_node: resumed the search saved in %s: %zu views taken, %zu viewpoints "
          "failed, %.1f%% seen%s",
          state_file_.c_str(), session_->views().size(), session_->failed().size(),
          100 * session_->coverage(),
          last_decision_.empty()
              ? ""
              : (", the goal to viewpoint " + std::to_string(goal_viewpoint_) + " sent again")
                    .c_str());
      return;
    } catch (const std::exception& e) {
      // Nothing of it is kept: the search starts from nothing. (json's own text is not for the
      // user.)
      why = dynamic_cast<const nlohmann::json::exception*>(&e)
                ? std::string("missing fields a node state has, or holds values of another type")
                : std::string("not consistent with the bundle (") + forNode(e) + ")";
      session_->reset();
      views_ = goals_sent_ = goals_failed_ = decisions_ = resumed_views_ = 0;
      found_ = false;
      targets_ = json::array();
      home_.reset();
      goal_pose_.reset();
      goal_viewpoint_ = -1;
      last_decision_.clear();
      applied_.clear();
      started_ = ros::Time();
    }
  }
  const std::filesystem::path aside = setAside(state_file_);
  ROS_WARN("vantage_node: %s is %s: set aside as %s, not used; a new search starts", name.c_str(),
           why.c_str(), aside.c_str());
}

void Node::resendGoal() {
  json rec = json::parse(last_decision_);
  rec["trigger"] = "resume";
  rec["resent"] = true;  // the decision made before the node stopped, not made again
  rec["applied_clouds"] = stampsJson(applied_);
  applied_.clear();
  publishDecision(rec.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const geometry_msgs::PoseStamped view = poseInMap(*goal_pose_);
  next_view_pub_.publish(view);
  if (mode_ == "publish_only") {
    setState(State::kPublished, "resumed");
  } else {
    sendGoal(view, State::kMoving);
  }
}

}  // namespace vantage::ros_node
