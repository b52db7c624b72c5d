#!/usr/bin/python3
"""rostest: vantage_node under faults (faults.test). In one search, in this order:
- a goal move_base accepts and never drives: given up after ~progress_timeout, blacklisted;
- the node killed with SIGKILL while moving, restarted by roslaunch: it resumes from ~state_file
  (the views, the blacklist, the explored cells), sends the goal it had in flight again, and
  never takes a view again;
- tf withheld for 10 s: the search pauses (clouds dropped and counted) and goes on;
- move_base killed with SIGKILL mid-goal and restarted: the node waits, then plans again, and the
  lost goal is not counted as a failed one.
The search must then end as an uninterrupted one does ("no reachable viewpoint"); the bag (~bag)
is replayed against `vantage plan` by test_replay.py, decision by decision."""
import json
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest
from recorder import Recorder
from move_base_msgs.msg import MoveBaseActionGoal, MoveBaseActionResult
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64, String
from tf2_msgs.msg import TFMessage
from vantage_ros.msg import Status

CLOUD = "/camera/depth_registered/points"


def pid_of(name):
    uri = rosnode.get_api_uri(rosgraph.Master("/test_faults"), name, skip_cache=True)
    return xmlrpc.client.ServerProxy(uri).getPid("/test_faults")[2]


class TestFaults(unittest.TestCase):
    def setUp(self):
        self.rec = Recorder(rospy.get_param("~bag"), [
            (CLOUD, PointCloud2), ("/tf", TFMessage), ("/tf_static", TFMessage),
            ("/vantage/decision", String), ("/vantage/status", Status),
            ("/move_base/goal", MoveBaseActionGoal), ("/move_base/result", MoveBaseActionResult)])
        self.withhold = rospy.Publisher("/test/withhold_tf", Float64, queue_size=1, latch=True)

    def messages(self, topic, since=0.0):
        return self.rec.messages(topic, since)

    def status(self):
        st = self.messages("/vantage/status")
        return st[-1] if st else None

    def decisions(self, since=0.0):
        return [json.loads(m.data) for m in self.messages("/vantage/decision", since)]

    def wait_for(self, predicate, timeout, what):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            if predicate():
                return
            time.sleep(0.05)
        st = self.status()
        self.fail("timed out after %.0f s waiting for %s (status: %s, %s)"
                  % (timeout, what, st.state if st else None, st.reason if st else None))

    def test_faults(self):
        figures = {}
        # 1. Goal 1 is accepted and never driven: no progress in 4 s, blacklisted, replanned.
        self.wait_for(lambda: self.status() and self.status().no_progress >= 1, 90,
                      "the stalled goal to be given up")
        self.wait_for(lambda: [d for d in self.decisions() if d["trigger"] == "goal_no_progress"],
                      10, "the decision after the stalled goal")
        stalled = [d for d in self.decisions() if d["trigger"] == "goal_no_progress"][0]
        goal_1 = self.decisions()[1]["plan"]["viewpoint"]["index"]
        self.assertIn(goal_1, stalled["failed_goals"])

        # 2. kill -9 while moving, after three views; roslaunch restarts the node.
        def moving_after_views():
            st = self.status()
            return st and st.views >= 3 and st.state == "moving"
        self.wait_for(moving_after_views, 120, "three views and a goal in flight")
        in_flight = self.decisions()[-1]["plan"]["viewpoint"]["index"]
        path = rospy.get_param("~state_file")
        with open(path) as f:
            saved = json.load(f)
        self.assertEqual(saved["format"], "vantage-node-state")
        self.assertEqual(saved["goal"]["viewpoint"], in_flight)
        before = saved["session"]["views"]
        pid = pid_of("/vantage")
        killed = time.time()
        os.kill(pid, signal.SIGKILL)
        self.wait_for(lambda: [s for s in self.messages("/vantage/status", killed)
                               if s.resumed_views > 0], 60, "the restarted node's status")
        resumed = [s for s in self.messages("/vantage/status", killed) if s.resumed_views > 0][0]
        self.assertEqual(resumed.resumed_views, len(before))
        self.wait_for(lambda: self.decisions(killed), 30, "a decision after the restart")
        first = self.decisions(killed)[0]
        self.assertEqual(first["trigger"], "resume")
        self.assertTrue(first.get("resent"))
        self.assertEqual(first["plan"]["viewpoint"]["index"], in_flight,
                         "the goal in flight at the kill was not sent again")
        figures["resumed_views"] = resumed.resumed_views
        figures["restart_to_goal_s"] = min(
            t for t, _ in self.rec.timed("/vantage/decision") if t >= killed) - killed

        # 3. tf withheld for 10 s: paused, clouds dropped, then the search goes on.
        self.wait_for(lambda: self.status().views >= resumed.resumed_views + 1, 60,
                      "a view after the restart")
        dropped, pauses = self.status().clouds_dropped, self.status().pauses
        withheld = time.time()
        self.withhold.publish(Float64(10.0))
        self.wait_for(lambda: self.status().state == "paused", 5, "the search to pause")
        self.assertIn("no tf from map to base_link", self.status().reason)
        self.wait_for(lambda: time.time() > withheld + 9 and self.status().state != "paused", 20,
                      "the search to go on after tf is back")
        paused = [s for s in self.messages("/vantage/status", withheld) if s.state == "paused"]
        back = [t for t, s in self.rec.timed("/vantage/status") if t > withheld and s.state != "paused"
                and s.pauses > pauses]
        figures["paused_s"] = back[0] - withheld
        self.assertGreater(figures["paused_s"], 9.0)
        self.assertGreater(self.status().clouds_dropped, dropped,
                           "no cloud was dropped while tf was missing")
        self.assertTrue(paused)
        self.assertEqual(self.status().pauses, pauses + 1)

        # 4. move_base killed mid-goal, restarted 3 s later by roslaunch.
        self.wait_for(lambda: self.status().state == "moving", 60, "a goal in flight")
        failed = self.status().goals_failed
        mb_killed = time.time()
        os.kill(pid_of("/move_base"), signal.SIGKILL)
        self.wait_for(lambda: self.status().state == "waiting_for_move_base", 10,
                      "the node to see move_base gone")
        self.wait_for(lambda: [d for d in self.decisions(mb_killed)
                               if d["trigger"] == "move_base_back"], 60,
                      "a decision when move_base is back")
        self.assertEqual(self.status().goals_failed, failed, "the lost goal counted as failed")

        # The search ends as an uninterrupted one does; no view was taken twice.
        self.wait_for(lambda: self.status().state == "ended", 150, "the search to end")
        final = self.status()
        self.assertIn("no reachable viewpoint", final.reason)
        with open(path) as f:
            last = json.load(f)
        views = last["session"]["views"]
        self.assertEqual(len(views), len(set(views)), "a view was taken twice: %s" % views)
        self.assertEqual(views[:len(before)], before)
        after = [d["plan"]["viewpoint"]["index"] for d in self.decisions(killed)
                 if not d.get("resent") and d["plan"]["viewpoint"]]
        self.assertFalse(set(after) & set(before), "a view taken before the kill was chosen again")
        self.assertTrue(last["ended"])

        self.rec.close()
        figures.update({"reason": final.reason, "views": len(views), "coverage": final.coverage,
                        "goals_failed": final.goals_failed,
                        "move_base_losses": final.move_base_losses,
                        "clouds_dropped": final.clouds_dropped})
        with open(rospy.get_param("~results"), "w") as f:
            json.dump(figures, f, indent=2)
        print("faults: %s" % json.dumps(figures))

    def tearDown(self):
        self.rec.close()


if __name__ == "__main__":
    rospy.init_node("test_faults")
    rostest.rosrun("vantage_ros", "faults", TestFaults)
