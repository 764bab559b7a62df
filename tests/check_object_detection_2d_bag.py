#!/usr/bin/python3
"""rostest checker: object_detection_2d on the recorded camera stream of tests/data/camera_table_1.bag answers
every frame of it the same way: both models searched, the cereal box found within 5 cm of its true centre in
`map` (from the world file, as check_object_detection_2d.py computes it) with its class and a positive region,
the soda can (on another table) not reported."""
import math
import threading
import unittest

import rospy
import rostest
from objsearch_msgs.msg import DetectionArray

from check_object_detection_2d import cereal_centre

ANSWERS = 4


class ObjectDetection2dBag(unittest.TestCase):
    def test_every_recorded_frame_gives_the_cereal(self):
        rospy.init_node("check_object_detection_2d_bag")
        truth = cereal_centre(rospy.get_param("~world"))
        answers = []
        done = threading.Event()

        def on_detections(m):
            answers.append(m)
            if len(answers) >= ANSWERS:
                done.set()

        rospy.Subscriber("detections", DetectionArray, on_detections)
        self.assertTrue(done.wait(75.0), "%d answers to the bag's frames in 75 s, want %d" % (len(answers), ANSWERS))
        stamps = set()
        for m in answers[:ANSWERS]:
            stamps.add(m.header.stamp.to_nsec())
            self.assertEqual(sorted(m.searched), ["cereal", "coke"])
            self.assertTrue(m.has_sensor_pose_map, "no sensor pose in map: tf from the bag not used")
            self.assertEqual([d.instance_id for d in m.detections], ["cereal"])
            d = m.detections[0]
            p = d.pose_map.position
            error = math.dist((p.x, p.y, p.z), truth)
            rospy.loginfo("frame %d: cereal at (%.3f, %.3f, %.3f), truth (%.3f, %.3f, %.3f): %.1f cm, confidence %.2f",
                          m.header.stamp.to_nsec(), p.x, p.y, p.z, *truth, 100 * error, d.confidence)
            self.assertLess(error, 0.05)
            self.assertEqual(d.object_class, "cereal_box")
            self.assertGreater(d.roi.width, 10)
        self.assertLessEqual(len(stamps), 2, "answers stamped with a frame that is not in the bag")


if __name__ == "__main__":
    rostest.rosrun("objsearch", "object_detection_2d_on_a_bag", ObjectDetection2dBag)
