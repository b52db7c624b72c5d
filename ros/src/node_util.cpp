// vantage_node: conversions between ROS messages and vantage types, and the node's error text.
#include "node.h"

namespace vantage::ros_node {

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

}  // namespace vantage::ros_node
