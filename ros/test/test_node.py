#!/usr/bin/python3
"""rostest: vantage_node searches with a real roscore, the test-side move_base and the rendered
camera. It records what crossed the wire in a bag (~bag) for the replay test, and the decision
latency and the run's figures in ~results (JSON)."""
import json
import os
import time
import unittest

import rospy
import rostest
from recorder import Recorder
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseActionGoal, MoveBaseActionResult
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
from vantage_ros.msg import DetectionArray, Status
from vantage_ros.srv import Blacklist, PlanOnce
from visualization_msgs.msg import MarkerArray

CLOUD = "/camera/depth_registered/points"


def wait_for(predicate, timeout, what):
    end = time.time() + timeout
    while time.time() < end and not rospy.is_shutdown():
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


class TestSearch(unittest.TestCase):
    def setUp(self):
        recorded = [(CLOUD, PointCloud2), ("/tf", TFMessage), ("/tf_static", TFMessage),
                    ("/vantage/decision", String), ("/vantage/status", Status),
                    ("/vantage/next_view", PoseStamped), ("/vantage/explored", MarkerArray),
                    ("/vantage/detections", DetectionArray), ("/move_base/goal", MoveBaseActionGoal),
                    ("/move_base/result", MoveBaseActionResult),
                    ("/vantage/potential_map", OccupancyGrid)]
        self.rec = Recorder(rospy.get_param("~bag"), recorded, queue_size=50)
        self.rosout = []
        rospy.Subscriber("/rosout", Log, lambda m: self.rosout.append(m))
        self.bad_cloud = rospy.Publisher(CLOUD, PointCloud2, queue_size=1)

    def messages(self, topic, since=0.0):
        return self.rec.messages(topic, since)

    def test_search(self):
        t0 = time.time()
        limit = rospy.get_param("~time_limit", 240) - 40  # rostest kills the test at the limit
        wait_for(lambda: self.messages("/vantage/potential_map"), 30, "the potential map")
        grid = self.messages("/vantage/potential_map")[-1]
        self.assertGreater(grid.info.width * grid.info.height, 0)
        self.assertIn(50, grid.data, "no container cell in the potential map")

        wait_for(lambda: self.messages("/move_base/goal"), 30, "the first goal")
        first_goal_s = self.rec.timed("/move_base/goal")[0][0] - t0

        # A cloud in a frame nobody publishes: dropped with a warning, the node goes on.
        bad = PointCloud2()
        bad.header.stamp = rospy.Time.now()
        bad.header.frame_id = "nowhere"
        bad.height, bad.width, bad.point_step, bad.row_step = 1, 1, 12, 12
        bad.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
        bad.data = bytes(12)
        # A publisher made in setUp may not be connected yet (the message would be lost), and
        # the node ignores clouds once the search has ended: send it on a live connection, again
        # until the status counts it.
        wait_for(lambda: self.bad_cloud.get_num_connections() > 0, 10,
                 "the node to subscribe to %s" % CLOUD)
        bad_sent = time.time()

        def counted():
            st = self.messages("/vantage/status")
            return st and (st[-1].clouds_dropped >= 1 or st[-1].state == "ended")
        for _ in range(20):
            self.bad_cloud.publish(bad)
            try:
                wait_for(counted, 0.5, "the bad cloud to be counted")
                break
            except AssertionError:
                pass

        def ended():
            st = self.messages("/vantage/status")
            return st and st[-1].state == "ended"
        wait_for(ended, limit, "the search to end")
        final = self.messages("/vantage/status")[-1]
        self.assertTrue(final.reason, "the status does not say why the search ended")
        self.assertGreaterEqual(final.clouds_dropped, 1, "the cloud in frame 'nowhere' was used")
        self.assertTrue(any(t > bad_sent for t, _ in self.rec.timed("/vantage/status")),
                        "no status after the bad cloud: the node stopped")

        # The explored markers grow with the clouds.
        counts = [sum(len(m.points) for m in a.markers if m.ns == "explored" and m.action == 0)
                  for a in self.messages("/vantage/explored")]
        self.assertGreaterEqual(len(counts), 3)
        self.assertGreater(counts[-1], 0)
        self.assertEqual(counts, sorted(counts), "the explored area shrank")

        # Goal n is decision n's viewpoint. The rejected (ordinal 1) and the aborted (3) goals are
        # blacklisted, never sent again, and the next goal is another viewpoint.
        decisions = [json.loads(m.data) for m in self.messages("/vantage/decision")]
        goals = self.messages("/move_base/goal")
        self.assertEqual(len(goals), len(decisions))
        views = [d["plan"]["viewpoint"]["index"] for d in decisions]
        results = {r.status.goal_id.id: r.status.status for r in self.messages("/move_base/result")}
        for n in rospy.get_param("~reject") + rospy.get_param("~abort"):
            self.assertGreater(len(goals), n + 1, "the search ended before goal %d" % n)
            expected = 5 if n in rospy.get_param("~reject") else 4  # REJECTED, ABORTED
            self.assertEqual(results.get(goals[n].goal_id.id), expected)
            self.assertIn(views[n], final.blacklist)
            self.assertNotIn(views[n], views[n + 1:], "a failed viewpoint was chosen again")
            self.assertTrue(decisions[n + 1]["trigger"].startswith("goal_"))

        if rospy.get_param("~object"):
            self.assertTrue(self.messages("/vantage/detections"), "no detections were published")
        else:
            self.assertIn("no reachable viewpoint", final.reason)
        self.assertGreater(final.latency_p50_ms, 0)

        # Services: plan_once plans without moving; blacklist refuses a viewpoint not in the bundle.
        rospy.wait_for_service("/vantage/plan_once", 5)
        p = rospy.ServiceProxy("/vantage/plan_once", PlanOnce)("")
        self.assertTrue(p.ok, p.message)
        j = json.loads(p.json)
        if p.done:
            self.assertIsNone(j["viewpoint"])
        else:
            self.assertEqual(j["viewpoint"]["index"], p.viewpoint)
        b = rospy.ServiceProxy("/vantage/blacklist", Blacklist)(10 ** 12)
        self.assertFalse(b.ok)
        self.assertIn("~blacklist %d: not a viewpoint of " % 10 ** 12, b.message)

        # The nodes given a bundle that does not exist, a region of two corners, a camera tilted
        # past straight down, an unknown robot profile (in the library's words, as the command
        # line and Python refuse them), a negative ~goal_timeout, a string for
        # ~xy_goal_tolerance and a ~v_lin_mps of 0 said so in one FATAL line each.
        # They start 4 s after the others and a short search may be over before then: wait.
        def fatal_lines(name):
            return [m for m in list(self.rosout) if m.name == name and m.level == Log.FATAL]
        expected = {"/vantage_bad": "/nonexistent/bundle",
                    "/vantage_bad_region": "~region: 2 corners; at least 3 are needed",
                    "/vantage_bad_tilt": "~camera_tilt_deg 95.000000: must be in [-90, 90] degrees",
                    "/vantage_bad_robot": "~robot no_such_robot: no such built-in robot profile",
                    "/vantage_bad_timeout": "~goal_timeout -5.000000: must be in (0.000000, "
                                            "3600.000000] s",
                    "/vantage_bad_type": "~xy_goal_tolerance: must be a number (m)",
                    "/vantage_bad_speed": "~v_lin_mps 0.000000: must be in (0.000000, "
                                          "100.000000] m/s",
                    "/vantage_bad_policy": "~policy: unknown policy 'greedy'",
                    "/vantage_bad_age": "~max_cloud_age -1.000000: must be in (0.000000, ",
                    "/vantage_bad_state": "manifest.json exists and is not a vantage node state, "
                                          "so it is neither used nor replaced",
                    "/vantage_bad_save": "~save_clusters /tmp/clusters needs ~object and ~models"}
        for name, words in expected.items():
            try:
                wait_for(lambda: fatal_lines(name), 30, name + "'s FATAL line")
            except AssertionError:
                pass
            lines = fatal_lines(name)
            self.assertTrue(lines, "%s logged no FATAL line (rosout had: %s)"
                            % (name, sorted({(m.name, m.level) for m in self.rosout})))
            self.assertIn(words, lines[0].msg)
            self.assertEqual(len(lines[0].msg.splitlines()), 1)
        fatal = fatal_lines("/vantage_bad")
        # ~save_clusters: each cluster recognition segmented, a PCD with points, a CSV line each.
        saved = rospy.get_param("~save_clusters", "")
        if saved:
            pcds = sorted(f for f in os.listdir(saved) if f.endswith(".pcd"))
            self.assertTrue(pcds, "no cluster saved in %s" % saved)
            with open(os.path.join(saved, "clusters.csv")) as f:
                rows = f.read().splitlines()[1:]
            self.assertEqual(sorted(r.split(",")[0] for r in rows), pcds)
            for name in pcds:
                with open(os.path.join(saved, name), "rb") as f:
                    header = f.read(400).decode("ascii", "replace")
                points = [int(l.split()[1]) for l in header.splitlines() if l.startswith("POINTS")]
                self.assertTrue(points and points[0] > 0, "%s holds no point" % name)

        # The state of another bundle was set aside (kept, renamed) with a warning.
        def set_aside():
            return [m for m in list(self.rosout) if m.name == "/vantage_other_state"
                    and m.level == Log.WARN and "set aside as" in m.msg]
        wait_for(set_aside, 30, "the other bundle's state to be set aside")
        self.assertIn("is of another bundle than", set_aside()[0].msg)
        state = rospy.get_param("~results") + ".state.json"
        aside = [f for f in os.listdir(os.path.dirname(state))
                 if f.startswith(os.path.basename(state) + ".set-aside-")]
        self.assertTrue(aside, "the other bundle's state is gone")
        with open(os.path.join(os.path.dirname(state), sorted(aside)[-1])) as f:
            self.assertEqual(json.load(f)["bundle"], "/elsewhere/bundle")
        with open(os.path.join(rospy.get_param("~bundle"), "manifest.json")) as f:
            self.assertIn("vantage", f.read(), "the bundle's manifest was replaced")

        self.rec.close()
        figures = {
            "reason": final.reason, "found": final.found, "coverage": final.coverage,
            "views": final.views, "decisions": final.decisions, "goals_sent": final.goals_sent,
            "goals_failed": final.goals_failed, "clouds_received": final.clouds_received,
            "clouds_dropped": final.clouds_dropped, "elapsed_s": final.elapsed_s,
            "latency_p50_ms": final.latency_p50_ms, "latency_p99_ms": final.latency_p99_ms,
            "recognition_p50_ms": final.recognition_p50_ms,
            "recognition_p99_ms": final.recognition_p99_ms,
            "latencies_ms": [d["latency_ms"] for d in decisions if d["latency_ms"] >= 0],
            "observe_ms": [d["observe_ms"] for d in decisions if d["observe_ms"] >= 0],
            "plan_ms": [d["plan_ms"] for d in decisions],
            "first_goal_after_s": first_goal_s, "bad_bundle_message": fatal[0].msg,
        }
        with open(rospy.get_param("~results"), "w") as f:
            json.dump(figures, f, indent=2)
        print("vantage_node: %s; %d views, %d decisions, latency p50 %.1f ms p99 %.1f ms"
              % (final.reason, final.views, final.decisions, final.latency_p50_ms,
                 final.latency_p99_ms))

    def tearDown(self):
        self.rec.close()


if __name__ == "__main__":
    rospy.init_node("test_search")
    rostest.rosrun("vantage_ros", "search", TestSearch)
