#!/usr/bin/python3
"""rostest: a cloud flood (flood.test). Kinect-sized frames at ~rate_hz for ~duration_s into a
node that plans after each cloud it uses and recognises them on its worker thread. It must keep
only the newest cloud (the others dropped and counted), never decide on a cloud older than
~max_cloud_age, keep publishing its status at 1 Hz while recognition runs, and hold its memory
flat. ~results gets the decision latency (p50, p99), the clouds dropped and the RSS over time."""
import json
import os
import sys
import threading
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
import vantage
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import String
from vantage_ros.msg import Status

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from camera import base_to_camera, transform_msg  # noqa: E402

CLOUD = "/camera/depth_registered/points"


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


class TestFlood(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.decisions, self.status = [], []
        rospy.Subscriber("/vantage/decision", String, self.on_decision, queue_size=100)
        rospy.Subscriber("/vantage/status", Status, self.on_status, queue_size=100)
        self.pub = rospy.Publisher(CLOUD, PointCloud2, queue_size=1)

    def on_decision(self, m):
        d = json.loads(m.data)
        with self.lock:
            self.decisions.append((time.time(), d["latency_ms"], d["cloud_age_s"],
                                   d["observe_ms"], d["plan_ms"]))

    def on_status(self, m):
        with self.lock:
            self.status.append((time.time(), m))

    def frames(self, pose):
        bundle = vantage.Bundle(rospy.get_param("~bundle"))
        static = tf2_ros.StaticTransformBroadcaster()
        static.sendTransform(transform_msg(base_to_camera(bundle), "base_link",
                                           "camera_rgb_optical_frame", rospy.Time.now()))
        self.static = static
        renderer = vantage.Renderer(rospy.get_param("~world"), bundle)
        out = []
        for seed in range(1, 6):
            pts = np.ascontiguousarray(renderer.render(pose, noise="nguyen2012",
                                                       seed=seed)["points"], dtype=np.float32)
            msg = PointCloud2()
            msg.header.frame_id = "camera_rgb_optical_frame"
            msg.height, msg.width = pts.shape[0], pts.shape[1]
            msg.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
            msg.point_step, msg.row_step = 12, 12 * msg.width
            msg.is_dense = False
            msg.data = pts.tobytes()
            out.append(msg)
        return out

    def test_flood(self):
        duration = rospy.get_param("~duration_s")
        rate = rospy.get_param("~rate_hz")
        max_age = rospy.get_param("~max_cloud_age")
        frames = self.frames(tuple(rospy.get_param("~pose")))
        end = time.time() + 60
        while not self.status and time.time() < end:
            time.sleep(0.1)
        self.assertTrue(self.status, "no status from the node")
        uri = rosnode.get_api_uri(rosgraph.Master("/test_flood"), "/vantage", skip_cache=True)
        pid = xmlrpc.client.ServerProxy(uri).getPid("/test_flood")[2]
        while self.pub.get_num_connections() == 0:
            time.sleep(0.05)

        rss, sent, late = [], 0, 0
        t0 = time.time()
        next_sample = t0
        while time.time() < t0 + duration and not rospy.is_shutdown():
            tick = t0 + sent / rate
            if time.time() < tick:
                time.sleep(tick - time.time())
            elif time.time() > tick + 0.1:
                late += 1
            m = frames[sent % len(frames)]
            m.header.stamp = rospy.Time.now()
            self.pub.publish(m)
            sent += 1
            if time.time() >= next_sample:
                rss.append((round(time.time() - t0, 1), rss_kb(pid)))
                next_sample += 10
        elapsed = time.time() - t0
        time.sleep(2)
        rss.append((round(time.time() - t0, 1), rss_kb(pid)))

        with self.lock:
            decisions = list(self.decisions)
            status = list(self.status)
        final = status[-1][1]
        self.assertNotEqual(final.state, "ended", "the search ended: %s" % final.reason)
        lat = np.array([d[1] for d in decisions if d[0] >= t0 and d[1] >= 0])
        ages = np.array([d[2] for d in decisions if d[0] >= t0 and d[2] >= 0])
        observe = np.array([d[3] for d in decisions if d[0] >= t0 and d[3] >= 0])
        plan = np.array([d[4] for d in decisions if d[0] >= t0])
        gaps = np.diff([t for t, _ in status if t >= t0])
        # RSS once the node has settled (its first minute: the bundle's pages, the index) to the
        # end: flat within 5% and 16 MiB.
        settled = [kb for t, kb in rss if t >= min(60, duration / 2)][0]
        figures = {
            "duration_s": round(elapsed, 1), "clouds_sent": sent,
            "sent_hz": round(sent / elapsed, 1), "clouds_sent_late": late,
            "clouds_received": final.clouds_received, "clouds_superseded": final.clouds_superseded,
            "clouds_stale": final.clouds_stale, "clouds_dropped": final.clouds_dropped,
            "max_dropped_age_s": final.max_dropped_age_s,
            "decisions": len(lat), "decisions_hz": round(len(lat) / elapsed, 1),
            "latency_p50_ms": float(np.percentile(lat, 50)),
            "latency_p99_ms": float(np.percentile(lat, 99)),
            "max_cloud_age_used_s": float(ages.max()),
            # The latency is the tf wait (a cloud stamped now waits for the next transform, tf at
            # 20 Hz here), observe and plan.
            "observe_p50_ms": float(np.percentile(observe, 50)),
            "plan_p50_ms": float(np.percentile(plan, 50)),
            "recognition_p50_ms": final.recognition_p50_ms,
            "recognition_p99_ms": final.recognition_p99_ms,
            "recognitions_skipped": final.recognitions_skipped,
            "status_max_gap_s": float(gaps.max()),
            "rss_kb": rss, "rss_settled_kb": settled, "rss_end_kb": rss[-1][1],
        }
        with open(rospy.get_param("~results"), "w") as f:
            json.dump(figures, f, indent=1)
        print("flood: %s" % json.dumps({k: v for k, v in figures.items() if k != "rss_kb"}))
        # Every cloud either used (a decision each, in publish_only) or dropped and counted.
        self.assertEqual(final.clouds_received, figures["decisions"] + final.clouds_dropped)
        self.assertGreater(final.clouds_received, 0.95 * sent, "clouds lost before the node")
        self.assertLessEqual(figures["max_cloud_age_used_s"], max_age)
        self.assertGreater(figures["decisions"], duration)  # more than one a second
        self.assertGreater(final.recognition_p50_ms, 0, "recognition never ran")
        self.assertLess(figures["status_max_gap_s"], 2.5, "the node's main loop stalled")
        self.assertLess(rss[-1][1], settled * 1.05 + 16 * 1024, "memory grew: %s" % rss)


if __name__ == "__main__":
    rospy.init_node("test_flood")
    rostest.rosrun("vantage_ros", "flood", TestFlood)
