#!/usr/bin/python3
"""rostest checker: the latched objsearch_msgs/DetectionArray on /detections reads back through rospy and through
`rostopic echo` (so the genpy classes and rosrust_msg agree on the type and its MD5)."""
import subprocess
import threading
import unittest

import rospy
import rostest
from objsearch_msgs.msg import DetectionArray


def wait_for_last_array(timeout):
    """The script's last array (the one with a detection); earlier ones may arrive first."""
    got = threading.Event()
    last = []

    def keep(msg):
        if msg.detections:
            last.append(msg)
            got.set()

    sub = rospy.Subscriber("detections", DetectionArray, keep)
    try:
        if not got.wait(timeout):
            raise AssertionError("no DetectionArray with detections on /detections within %.0f s" % timeout)
    finally:
        sub.unregister()
    return last[0]


class CheckDetectionEcho(unittest.TestCase):
    def test_rospy_reads_the_last_array(self):
        msg = wait_for_last_array(30.0)
        self.assertEqual(msg.header.frame_id, "camera_rgb_optical_frame")
        self.assertEqual(list(msg.searched), ["coke", "cereal"])
        self.assertTrue(msg.has_sensor_pose_map)
        self.assertEqual(len(msg.detections), 1)
        d = msg.detections[0]
        self.assertEqual((d.object_class, d.instance_id, d.detector), ("sodacan", "coke", "sim"))
        self.assertAlmostEqual(d.confidence, 0.87, places=5)
        self.assertTrue(d.has_pose_map)
        self.assertAlmostEqual(d.pose_map.position.x, 2.1)
        self.assertEqual((d.roi.x_offset, d.roi.width), (352, 36))

    def test_rostopic_echo_prints_it(self):
        wait_for_last_array(30.0)
        out = subprocess.run(["rostopic", "echo", "-n1", "/detections"], capture_output=True, text=True,
                             timeout=30)
        self.assertEqual(out.returncode, 0, out.stderr)
        for line in ('frame_id: "camera_rgb_optical_frame"', 'instance_id: "coke"', 'detector: "sim"',
                     "x_offset: 352"):
            self.assertIn(line, out.stdout)


if __name__ == "__main__":
    rospy.init_node("check_detection_echo")
    rostest.rosrun("objsearch", "check_detection_echo", CheckDetectionEcho)
