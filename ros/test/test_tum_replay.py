#!/usr/bin/python3
"""rostest (tum_replay.test): the node's explored container cells after a real Kinect stream,
against `vantage replay`'s for the same frames and poses (BAG.replay.json, written beside the
bag by tum_to_bag.py). The node must use every cloud (none dropped), and its explored cells (less
any it gave up: those are marked explored without being seen) must be replay's."""
import json
import subprocess
import time
import unittest

import rosbag
import rospy
import rostest
import rosgraph
from vantage_ros.msg import Status


def rosgraph_subscribers():
    """(topic, [subscriber nodes]) as the master lists them."""
    return rosgraph.Master("/test_tum_replay").getSystemState()[1]


class TestTumReplay(unittest.TestCase):
    def test_tum_replay(self):
        bag = rospy.get_param("~bag")
        with rosbag.Bag(bag) as b:
            clouds = b.get_message_count("/camera/depth/points")
        with open(bag + ".replay.json") as f:
            replay = json.load(f)
        status = []
        rospy.Subscriber("/vantage/status", Status, status.append)
        # The bag starts once the node listens to the clouds (its first status comes after).
        end = time.time() + 60
        while time.time() < end and not rospy.get_published_topics("/vantage/status"):
            time.sleep(0.2)
        topic = "/camera/depth/points"
        while time.time() < end and not any(
                n == "/vantage" for t, subs in rosgraph_subscribers() if t == topic for n in subs):
            time.sleep(0.2)
        # --keep-alive: a player that exits at once loses its last message in flight.
        player = subprocess.Popen(["rosbag", "play", "--clock", "-q", "-k", "-d", "1", "-r",
                                   str(rospy.get_param("~rate")), bag])
        end, last, changed = time.time() + 240, -1, time.time()
        while time.time() < end and not (status and status[-1].clouds_received >= clouds
                                         and status[-1].state != "awaiting_cloud"):
            if status and status[-1].clouds_received != last:
                last, changed = status[-1].clouds_received, time.time()
            if time.time() - changed > 30:  # the bag is over
                break
            time.sleep(0.2)
        player.terminate()
        player.wait()
        time.sleep(2.0)  # the last cloud's decision and state file
        self.assertTrue(status, "no status from the node")
        final = status[-1]
        self.assertEqual(final.clouds_received, clouds, "the node did not get every cloud")
        self.assertEqual(final.clouds_dropped, 0, "the node dropped clouds (too slow?)")
        with open(rospy.get_param("~state_file")) as f:
            state = json.load(f)["session"]
        node = set(state["explored"]) - set(state["given_up"])
        cli = set(replay["explored_cells"])
        jaccard = len(node & cli) / max(1, len(node | cli))
        figures = {"clouds": clouds, "node_cells": len(node), "replay_cells": len(cli),
                   "given_up": len(state["given_up"]), "jaccard": jaccard,
                   "node_only": len(node - cli), "replay_only": len(cli - node),
                   "latency_p50_ms": final.latency_p50_ms, "latency_p99_ms": final.latency_p99_ms,
                   "decisions": final.decisions}
        with open(rospy.get_param("~results"), "w") as f:
            json.dump(figures, f, indent=1)
        print("tum_replay: %s" % json.dumps(figures))
        self.assertGreater(len(cli), 1000)
        self.assertEqual(node, cli, "the node's explored cells are not replay's: %s" % figures)


if __name__ == "__main__":
    rospy.init_node("test_tum_replay")
    rostest.rosrun("vantage_ros", "tum_replay", TestTumReplay)
