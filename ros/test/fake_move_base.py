#!/usr/bin/python3
"""A test-side move_base: a real actionlib server of move_base_msgs/MoveBaseAction that moves the
robot's tf frame (map -> base_link) to each goal after ~travel_s, and rejects or aborts the goals
whose ordinal (0 = the first goal) is listed in ~reject or ~abort, and accepts but never moves
toward those in ~stall. With ~follow, no action server: the robot is driven to each pose
published on ~follow (as for vantage_node's publish_only mode, where something else drives the
robot).

~role splits it in two for the fault tests, as on a robot where move_base can die while
localisation goes on: "robot" only publishes tf (the pose set on /test/set_pose, the current one
latched on /test/robot_pose; /test/withhold_tf (seconds) stops tf that long); "server" only serves
move_base, taking the pose from /test/robot_pose at start and setting it on /test/set_pose at each
goal's end. The default, "both", is one node that does both."""
import math
import threading
import time

import actionlib
import rospy
import tf2_ros
from geometry_msgs.msg import Pose2D, PoseStamped, TransformStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from std_msgs.msg import Float64


class FakeMoveBase:
    def __init__(self):
        self.lock = threading.Lock()
        self.role = rospy.get_param("~role", "both")
        self.withhold_until = 0.0
        start = rospy.get_param("~start", [])
        if self.role == "server":  # the robot node knows where the robot is
            p = rospy.wait_for_message("/test/robot_pose", Pose2D, timeout=60)
            start = [p.x, p.y, p.theta]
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
        self.stall = set(rospy.get_param("~stall", []))
        self.travel_s = rospy.get_param("~travel_s", 0.3)
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.robot_frame = rospy.get_param("~robot_frame", "base_link")
        self.count = 0
        self.set_pose = rospy.Publisher("/test/set_pose", Pose2D, queue_size=5, latch=True)
        if self.role == "robot":
            self.robot_pose = rospy.Publisher("/test/robot_pose", Pose2D, queue_size=1, latch=True)
            self.robot_pose.publish(Pose2D(*self.pose))
            rospy.Subscriber("/test/set_pose", Pose2D, self.on_set_pose)
            rospy.Subscriber("/test/withhold_tf", Float64, self.on_withhold)
        follow = rospy.get_param("~follow", "")
        if follow:
            rospy.Subscriber(follow, PoseStamped, self.on_pose)
        elif self.role != "robot":
            self.server = actionlib.ActionServer("move_base", MoveBaseAction, self.on_goal,
                                                 self.on_cancel, auto_start=False)
            self.server.start()
        if self.role != "server":
            self.tf = tf2_ros.TransformBroadcaster()
            rospy.Timer(rospy.Duration(0.05), self.publish_tf)

    def on_set_pose(self, p):
        with self.lock:
            self.pose = [p.x, p.y, p.theta]
        self.robot_pose.publish(p)

    def on_withhold(self, m):
        rospy.loginfo("fake move_base: tf withheld for %.1f s (test)", m.data)
        self.withhold_until = time.time() + m.data

    def move_to(self, pose):
        with self.lock:
            self.pose = pose
        if self.role == "server":
            self.set_pose.publish(Pose2D(*pose))

    def publish_tf(self, _event):
        if time.time() < self.withhold_until:
            return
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
        if n in self.stall:  # accepted, and the robot never moves (the node's progress timeout)
            return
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
        self.move_to([p.position.x, p.position.y, yaw])
        # The new pose is on tf before move_base reports success (through the robot node: later).
        rospy.sleep(0.1 if self.role == "both" else 0.3)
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
