#!/usr/bin/python3
"""A recorded TUM RGB-D sequence as a ROS bag, for the node: each frame `vantage replay` uses
(`--every EVERY`, its nearest ground-truth pose within --max-dt) as an organized PointCloud2 in
the camera's optical frame, back-projected from the 16-bit depth PNG with TUM fr1's intrinsics
(depth / 5000 m, 0: no return -> NaN), and /tf map -> camera_rgb_optical_frame at the frame's
stamp with that pose; /tf_static holds map -> base_link at the bundle's middle viewpoint position
(the robot the node plans for; the hand-held camera is not on it). Beside the bag, OUT.replay.json
is what `vantage replay --json` printed for the same frames.

usage: tum_to_bag.py TUM_DIR BUNDLE VANTAGE_BINARY OUT.bag [EVERY]"""
import json
import os
import subprocess
import sys

import numpy as np
import rosbag
import rospy
import vantage
from geometry_msgs.msg import TransformStamped
from PIL import Image
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage

FX, FY, CX, CY, SCALE = 517.3, 516.5, 318.6, 255.3, 5000.0


def transform(parent, child, stamp, xyz, q):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
     t.transform.rotation.w) = q
    return t


def cloud(png, stamp):
    d16 = np.asarray(Image.open(png), dtype=np.uint16)
    if d16.ndim != 2 or d16.shape != (480, 640):
        sys.exit("%s: not a 640x480 16-bit depth image" % png)
    h, w = d16.shape
    d = d16.astype(np.float64) / SCALE
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    # As vantage's depthToCloud: in double, then to float32.
    pts = np.stack([(u - CX) * d / FX, (v - CY) * d / FY, d], axis=-1).astype(np.float32)
    pts[d16 == 0] = np.nan
    m = PointCloud2()
    m.header.stamp = stamp
    m.header.frame_id = "camera_rgb_optical_frame"
    m.height, m.width = h, w
    m.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
    m.point_step, m.row_step = 12, 12 * w
    m.is_dense = False
    m.data = np.ascontiguousarray(pts).tobytes()
    return m


def main(tum, bundle_path, binary, out, every="1"):
    replay = subprocess.run([binary, "replay", bundle_path, "--tum", tum, "--every", every,
                             "--json"], check=True, capture_output=True, text=True).stdout
    with open(out + ".replay.json", "w") as f:
        f.write(replay)
    frames = [f for f in json.loads(replay)["frames"] if "skipped" not in f]
    b = vantage.Bundle(bundle_path)
    xy = b.viewpoints[::b.orientations, :2]
    base = xy[np.argmin(np.linalg.norm(xy - xy.mean(axis=0), axis=1))]
    with rosbag.Bag(out, "w") as bag:
        t0 = rospy.Time.from_sec(frames[0]["timestamp"])
        static = TFMessage([transform("map", "base_link", t0, (base[0], base[1], 0.0),
                                      (0.0, 0.0, 0.0, 1.0))])
        bag.write("/tf_static", static, t0)
        for f in frames:
            stamp = rospy.Time.from_sec(f["timestamp"])
            p = f["pose"]
            bag.write("/tf", TFMessage([transform("map", "camera_rgb_optical_frame", stamp,
                                                  p[:3], p[3:])]), stamp)
            bag.write("/camera/depth/points", cloud(os.path.join(tum, f["depth"]), stamp), stamp)
    print("tum_to_bag: %d frames of %s in %s" % (len(frames), tum, out))


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
