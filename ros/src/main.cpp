// vantage_node: the ROS 1 node (node.h).
#include "node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vantage");
  vantage::ros_node::Node node;
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
