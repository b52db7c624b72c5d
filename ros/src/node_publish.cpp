// vantage_node: the status, the maps and the RViz markers it publishes.
#include "node.h"

namespace vantage::ros_node {

void Node::publishStatus() {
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
  {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    st.clouds_received = clouds_received_;
    st.clouds_dropped = clouds_dropped_;
    st.clouds_superseded = clouds_superseded_;
    st.clouds_stale = clouds_stale_;
    st.max_dropped_age_s = max_dropped_age_s_;
  }
  {
    std::lock_guard<std::mutex> lock(recognition_mutex_);
    st.recognitions_skipped = recognitions_skipped_;
  }
  st.resumed_views = resumed_views_;
  st.pauses = pauses_;
  st.move_base_losses = move_base_losses_;
  st.no_progress = no_progress_;
  st.elapsed_s = started_.isZero() ? 0 : (last_status_ - started_).toSec();
  st.latency_p50_ms = latencies_ms_.percentile(0.5);
  st.latency_p99_ms = latencies_ms_.percentile(0.99);
  st.recognition_p50_ms = recognize_ms_.percentile(0.5);
  st.recognition_p99_ms = recognize_ms_.percentile(0.99);
  st.decisions = decisions_;
  status_pub_.publish(st);
}

void Node::publishMaps() {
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

void Node::publishExplored() {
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

void Node::publishViewpoints(const Plan& plan) {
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
  for (size_t i = 0; i < failed.size(); ++i) arrow(static_cast<int>(i) + 1, failed[i], 0.9f, 0.1f);
  viewpoints_pub_.publish(a);
}

}  // namespace vantage::ros_node
