"""What the ROS tests hear: every message of the given topics kept with its arrival time and
written to a bag (for the replay tests), until close()."""
import threading
import time

import rosbag
import rospy


class Recorder:
    def __init__(self, bag_path, topics, queue_size=100):
        self.lock = threading.Lock()
        self.bag = rosbag.Bag(bag_path, "w", compression="lz4")
        self.seen = {}  # topic: [(arrival time, message)]
        for topic, kind in topics:
            rospy.Subscriber(topic, kind, self.record, callback_args=topic, queue_size=queue_size)

    def record(self, msg, topic):
        with self.lock:
            self.seen.setdefault(topic, []).append((time.time(), msg))
            if self.bag is not None:
                self.bag.write(topic, msg)

    def timed(self, topic, since=0.0):
        """[(arrival time, message)] of `topic` that arrived at `since` or later."""
        with self.lock:
            return [(t, m) for t, m in self.seen.get(topic, []) if t >= since]

    def messages(self, topic, since=0.0):
        return [m for _, m in self.timed(topic, since)]

    def close(self):
        with self.lock:
            if self.bag is not None:
                self.bag.close()
                self.bag = None
