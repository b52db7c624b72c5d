#!/usr/bin/python3
"""The rostest run's bag, replayed offline: for every decision the node published, the explored
mask is rebuilt from the clouds the node had applied (each decision lists those since the one
before; vantage's observe through the Python
module, each cloud's camera pose from the bag's own tf at its stamp), and `vantage plan` on the
bundle with the node's robot pose, that mask, its blacklist and policy must print exactly the
node's decision (viewpoint, score, NewA, time, path).

usage: test_replay.py BAG BUNDLE VANTAGE_BINARY [EVERY]
EVERY: compare every n-th decision and the last (default 1: all); each comparison runs
`vantage plan`, which reads and checks the whole bundle."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import rosbag
import rospy
import tf2_py
import vantage

CLOUD = "/camera/depth_registered/points"


def matrix(t):
    x, y, z, w = t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = t.translation.x, t.translation.y, t.translation.z
    return T


def camera_pose(buf, cloud, first_tf):
    """The map -> camera transform at the cloud's stamp. A cloud stamped before the bag's first
    /tf (the recorder's /tf subscription connected after its cloud one, seen once in a loaded
    run: 0.05 s) takes the first transforms the bag holds: the robot stands still until the first
    decision's goal, and a pose that differed would make the plans differ, not agree."""
    try:
        return buf.lookup_transform_core("map", cloud.header.frame_id, cloud.header.stamp).transform
    except tf2_py.ExtrapolationException:
        first = max(first_tf.values()) if first_tf else None
        if first is None or cloud.header.stamp >= first:
            raise
        return buf.lookup_transform_core("map", cloud.header.frame_id, first).transform


def main(bag_path, bundle_path, binary, every="1"):
    every = int(every)
    buf = tf2_py.BufferCore(rospy.Duration(3600))
    clouds, decisions, ambiguous = {}, [], set()
    first_tf = {}  # child frame: the stamp of its first transform in the bag
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages():
            if topic == "/tf":
                for t in msg.transforms:
                    buf.set_transform(t, "bag")
                    first_tf.setdefault(t.child_frame_id, t.header.stamp)
            elif topic == "/tf_static":
                for t in msg.transforms:
                    buf.set_transform_static(t, "bag")
            elif topic == CLOUD and msg.header.frame_id != "nowhere":
                key = (msg.header.stamp.secs, msg.header.stamp.nsecs)
                if key in clouds and clouds[key].data != msg.data:
                    ambiguous.add(key)  # which of them the node used, its record cannot say
                clouds[key] = msg
            elif topic == "/vantage/decision":
                decisions.append(json.loads(msg.data))
    if not decisions:
        sys.exit("replay: the bag holds no decision")
    search = vantage.Search(vantage.Bundle(bundle_path))
    applied, compared = 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        mask = os.path.join(tmp, "explored.npy")
        for i, d in enumerate(decisions):
            # The clouds that changed the search since the node's previous decision.
            for s in [tuple(s) for s in d["applied_clouds"]]:
                if s not in clouds:
                    sys.exit("replay: decision %d names cloud %s, which is not in the bag" % (i, s))
                if s in ambiguous:
                    sys.exit("replay: decision %d names cloud %s, and the bag holds two different "
                             "clouds of that stamp (the camera must stamp each frame apart)"
                             % (i, s))
                m = clouds[s]
                T = matrix(camera_pose(buf, m, first_tf))
                pts = np.frombuffer(m.data, dtype=np.float32).reshape(
                    m.height, m.width, m.point_step // 4)[..., :3]
                search.observe(pts, T)
                applied += 1
            if d.get("resent"):  # a goal decided before the node was restarted, sent again
                continue
            if i % every and i != len(decisions) - 1:
                continue
            compared += 1
            explored = search.explored
            explored[d["given_up_cells"]] = 1  # V's promises the clouds never kept, given up
            np.save(mask, explored)
            x, y, yaw = d["robot_pose"]
            cmd = [binary, "plan", bundle_path, "--pose", "%r,%r,%r" % (x, y, yaw), "--explored",
                   mask, "--policy", d["policy"]]
            if d["blacklist"]:
                cmd += ["--blacklist", ",".join(str(v) for v in d["blacklist"])]
            cli = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            if cli != d["plan"]:
                sys.exit("replay: decision %d (%s) differs from vantage plan:\n node %s\n  cli %s"
                         % (i, d["trigger"], json.dumps(d["plan"])[:400], json.dumps(cli)[:400]))
    print("replay: %d of the node's %d decisions (every %d-th and the last), from %d clouds, "
          "are what vantage plan prints" % (compared, len(decisions), every, applied))


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    main(*sys.argv[1:])
