#!/usr/bin/python3
"""A test-side move_base: a real actionlib server of move_base_msgs/MoveBaseAction that moves the
robot's tf frame (map -> base_link) to each goal after ~travel_s, and rejects or aborts the goals
whose ordinal (0 = the first goal) is listed in ~reject or ~abort. With ~follow, no action server:
the robot is driven to each pose published on ~follow (as for vantage_node's publish_only mode,
where something else drives the robot)."""
import math
import threading

import actionlib
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, TransformStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult


class FakeMoveBase:
    def __init__(self):
        self.lock = threading.Lock()
        start = rospy.get_param("~start", [])
        if not start:  # the viewpoint position nearest the middle of the bundle's positions
            import numpy as np
            import vantage
            b = vantage.Bundle(rospy.get_param("~bundle"))
            xy = b.viewpoints[::b.orientations, :2]
            start = list(xy[np.argmin(np.linalg.norm(xy - xy.mean(axis=0), axis=1))]) + [0.0]
        self.pose = [float(v) for v in start]
        rospy.loginfo("fake move_base: the robot starts at (%.2f, %.2f, %.2f)", *self.pose)
        self.reject = set(rospy.get_param("~reject", []))
        self.abort = set(rospy.get_param("~abort", []))
        self.travel_s = rospy.get_param("~travel_s", 0.3)
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.robot_frame = rospy.get_param("~robot_frame", "base_link")
        self.count = 0
        self.tf = tf2_ros.TransformBroadcaster()
        follow = rospy.get_param("~follow", "")
        if follow:
            rospy.Subscriber(follow, PoseStamped, self.on_pose)
        else:
            self.server = actionlib.ActionServer("move_base", MoveBaseAction, self.on_goal,
                                                 self.on_cancel, auto_start=False)
            self.server.start()
        rospy.Timer(rospy.Duration(0.05), self.publish_tf)

    def publish_tf(self, _event):
        with self.lock:
            x, y, yaw = self.pose
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id = self.map_frame
        t.child_frame_id = self.robot_frame
        t.transform.translation.x, t.transform.translation.y = x, y
        t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        try:
            self.tf.sendTransform(t)
        except rospy.ROSException:  # shutting down
            pass

    def on_goal(self, gh):
        with self.lock:
            n = self.count
            self.count += 1
        if n in self.reject:
            gh.set_rejected(text="fake move_base: goal %d rejected (test)" % n)
            return
        gh.set_accepted()
        threading.Timer(self.travel_s, self.finish, args=(gh, n)).start()

    def finish(self, gh, n):
        status = gh.get_goal_status().status
        if status not in (1,):  # ACTIVE only: a cancelled goal stays cancelled
            return
        if n in self.abort:
            gh.set_aborted(MoveBaseResult(), "fake move_base: goal %d aborted (test)" % n)
            return
        p = gh.get_goal().target_pose.pose
        yaw = 2 * math.atan2(p.orientation.z, p.orientation.w)
        with self.lock:
            self.pose = [p.position.x, p.position.y, yaw]
        rospy.sleep(0.1)  # the new pose is on tf before move_base reports success
        gh.set_succeeded(MoveBaseResult(), "arrived")

    def on_pose(self, msg):
        def drive():
            p = msg.pose
            with self.lock:
                self.pose = [p.position.x, p.position.y,
                             2 * math.atan2(p.orientation.z, p.orientation.w)]
        threading.Timer(self.travel_s, drive).start()

    def on_cancel(self, gh):
        gh.set_canceled()


if __name__ == "__main__":
    rospy.init_node("move_base")
    FakeMoveBase()
    rospy.spin()
