#!/usr/bin/python3
"""A test-side depth camera: frames of ~world rendered by vantage's depth camera (the Python
module's Renderer: the renderer `vantage render` uses) at the robot's tf pose, published as
organized sensor_msgs/PointCloud2 in the camera's optical frame, with the static transform
base_link -> camera from the bundle's camera mount. A frame when the robot has moved, one right
after each move_base result (a streaming camera's next frame at the goal), and one every
~heartbeat_s while it stands; each stamped with its transform's stamp (one frame per stamp), or
with the time now while tf is missing."""
import math

import numpy as np
import rospy
import tf2_ros
import vantage
from geometry_msgs.msg import TransformStamped
from move_base_msgs.msg import MoveBaseActionResult
from sensor_msgs.msg import PointCloud2, PointField


def transform_msg(T, parent, child, stamp):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = T[:3, 3]
    R = T[:3, :3]
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z = x, y, z
    t.transform.rotation.w = w
    return t


def base_to_camera(bundle):
    """T_base_camera of the bake's mount: viewpoint 0's camera pose seen from its robot pose."""
    x, y, yaw = bundle.viewpoints[0][:3]
    T_map_base = np.eye(4)
    T_map_base[:3, :3] = [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                          [0, 0, 1]]
    T_map_base[:2, 3] = x, y
    return np.linalg.inv(T_map_base) @ bundle.camera_pose(0)


def main():
    rospy.init_node("camera")
    bundle = vantage.Bundle(rospy.get_param("~bundle"))
    renderer = vantage.Renderer(rospy.get_param("~world"), bundle)
    noise = rospy.get_param("~noise", "nguyen2012")
    heartbeat = rospy.get_param("~heartbeat_s", 3.0)
    results = []
    rospy.Subscriber("move_base/result", MoveBaseActionResult, lambda m: results.append(m))
    map_frame = rospy.get_param("~map_frame", "map")
    robot_frame = rospy.get_param("~robot_frame", "base_link")
    camera_frame = rospy.get_param("~camera_frame", "camera_rgb_optical_frame")
    static = tf2_ros.StaticTransformBroadcaster()
    static.sendTransform(transform_msg(base_to_camera(bundle), robot_frame, camera_frame,
                                       rospy.Time.now()))
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    pub = rospy.Publisher("cloud", PointCloud2, queue_size=2)
    last, last_t, last_stamp, seed = None, rospy.Time(0), None, 1
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        try:
            t = buf.lookup_transform(map_frame, robot_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException):
            rate.sleep()
            continue
        now = rospy.Time.now()
        stamp = t.header.stamp  # the pose the frame is rendered at
        if (now - stamp).to_sec() > 0.5:
            # tf is missing: a camera's own clock runs on, its frames stamped when no transform
            # places them (the node must drop them).
            stamp = now
        elif stamp == last_stamp:  # one frame per transform: a stamp names one frame
            rate.sleep()
            continue
        q = t.transform.rotation
        pose = (t.transform.translation.x, t.transform.translation.y,
                2 * math.atan2(q.z, q.w))
        if pose != last or results or (now - last_t).to_sec() > heartbeat:
            del results[:]
            frame = renderer.render(pose, noise=noise, seed=seed)
            seed += 1
            pts = np.ascontiguousarray(frame["points"], dtype=np.float32)
            msg = PointCloud2()
            msg.header.stamp = stamp
            msg.header.frame_id = camera_frame
            msg.height, msg.width = pts.shape[0], pts.shape[1]
            msg.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
            msg.is_bigendian = False
            msg.point_step = 12
            msg.row_step = 12 * msg.width
            msg.is_dense = False
            msg.data = pts.tobytes()
            pub.publish(msg)
            last, last_t, last_stamp = pose, now, stamp
        rate.sleep()


if __name__ == "__main__":
    main()
