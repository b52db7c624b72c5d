#!/usr/bin/python3
"""rostest: publish_only mode. The node publishes the next view after the clouds, never sends a
move_base goal, ends when nothing reachable adds area, and ~reset starts the search again."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseActionGoal
from std_srvs.srv import Trigger
from vantage_ros.msg import Status


class TestPublishOnly(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.views, self.goals, self.status = [], [], []
        rospy.Subscriber("/vantage/next_view", PoseStamped, lambda m: self.add(self.views, m))
        rospy.Subscriber("/move_base/goal", MoveBaseActionGoal, lambda m: self.add(self.goals, m))
        rospy.Subscriber("/vantage/status", Status, lambda m: self.add(self.status, m))

    def add(self, where, m):
        with self.lock:
            where.append(m)

    def wait(self, predicate, timeout, what):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.05)
        self.fail("timed out after %.0f s waiting for %s" % (timeout, what))

    def test_publish_only(self):
        self.wait(lambda: self.status and self.status[-1].state == "ended", 150, "the end")
        final = self.status[-1]
        self.assertEqual(self.goals, [], "publish_only sent a move_base goal")
        self.assertGreaterEqual(final.views, 3)
        self.assertGreater(final.coverage, 0.5)
        self.assertIn("no reachable viewpoint", final.reason)
        distinct = {(round(v.pose.position.x, 3), round(v.pose.position.y, 3)) for v in self.views}
        self.assertGreaterEqual(len(distinct), 3)
        n = len(self.views)
        r = rospy.ServiceProxy("/vantage/reset", Trigger)()
        self.assertTrue(r.success, r.message)
        self.wait(lambda: len(self.views) > n, 30, "a next view after the reset")
        with self.lock:
            after = [s for s in self.status if s.header.stamp > final.header.stamp]
        self.assertTrue(any(s.coverage < final.coverage and s.views == 0 for s in after))
        print("publish_only: %d views, %.0f%% seen: %s" % (final.views, 100 * final.coverage,
                                                             final.reason))


if __name__ == "__main__":
    rospy.init_node("test_publish_only")
    rostest.rosrun("vantage_ros", "publish_only", TestPublishOnly)
