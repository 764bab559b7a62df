#!/usr/bin/python3
"""rostest checker: a recorded drive of rgbd_sim's sensor topics (tests/data/kitchen_sensors.bag, remade by
scripts/record-sensor-bag.sh), played with `rosbag play --clock` into object_recognition_3d and semantic_map.
- object_recognition_3d answers the bag's clouds (sensor pose from the bag's tf; a slow recognition skips the
  frames that arrive meanwhile), finds the cereal box on table_1 in the frames taken at table_1_south and the coke
  on table_2 in those taken at table_2_west, each within 5 cm of the truth in `map` (the objects stand at the
  tables' centres), and nothing else;
- semantic_map's latest evidence from each viewpoint is exactly that: cereal seen and coke not seen from
  table_1_south, coke seen and cereal not seen from table_2_west, and there is no other: the frames taken at
  table_1_south turned 60 degrees away from table_1 (a corner of it in view, its centre not) are answered by the
  3D detector and ignored by the semantic map with the reason (before the fix they were recorded as "cereal not
  seen").

Private parameter: kb (the knowledge-base file semantic_map writes)."""
import math
import os
import re
import sys
import time
import unittest

import rospy
import rostest
from objsearch_msgs.msg import DetectionArray

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402

EVIDENCE = re.compile(r"^evidence\(seen\((\w+),(\w+),-?\d+,(-?\d+)\),(true|false)\)\.$", re.M)
# maps/kitchen.layout.yaml: the tables' centres (rgbd_sim's placements put the objects there) and the viewpoints.
TRUTH = {"cereal": (2.0, 2.5), "coke": (4.5, 1.8)}
VIEWPOINTS = {"table_1_south": (2.0, 1.6, "cereal"), "table_2_west": (3.5, 1.8, "coke")}


def latest_evidence(path):
    """{(object, viewpoint): seen} of the newest observation of each object from each viewpoint."""
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        rows = sorted(EVIDENCE.findall(f.read()), key=lambda r: int(r[2]))
    return {(o, w): seen for o, w, _, seen in rows}


class SensorBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.kb = rospy.get_param("~kb")
        cls.rosout = watch.Rosout()
        cls.answers = []
        rospy.Subscriber("detections", DetectionArray, cls.answers.append, queue_size=100)
        # The frames at table_2_west come last in the bag.
        watch.wait_until(lambda: any(cls.at_viewpoint(m) == "table_2_west" for m in cls.answers), 150.0)
        time.sleep(2.0)  # wall time: the simulated clock stops with the bag

    @staticmethod
    def at_viewpoint(msg):
        """The viewpoint the sensor was at (within 0.3 m), if any."""
        p = msg.sensor_pose_map.position
        for name, (x, y, _) in VIEWPOINTS.items():
            if math.hypot(p.x - x, p.y - y) < 0.3:
                return name
        return None

    def test_1_every_frame_is_answered_with_the_sensor_pose_from_the_bags_tf(self):
        self.assertTrue(self.answers, "object_recognition_3d answered no frame of the bag")
        for m in self.answers:
            self.assertTrue(m.has_sensor_pose_map)
            self.assertEqual(m.header.frame_id, "camera_rgb_optical_frame")
            self.assertEqual(sorted(m.searched), ["cereal", "coke"])
        self.assertEqual({self.at_viewpoint(m) for m in self.answers} - {None}, set(VIEWPOINTS),
                         "frames from both viewpoints: %s" % [(m.sensor_pose_map.position.x,
                                                               m.sensor_pose_map.position.y) for m in self.answers])

    def test_2_each_viewpoint_shows_its_object_within_5_cm_of_the_truth(self):
        for name, (_, _, obj) in VIEWPOINTS.items():
            here = [m for m in self.answers if self.at_viewpoint(m) == name]
            found = [d for m in here for d in m.detections]
            self.assertTrue(found, "nothing found in the %d frames at %s" % (len(here), name))
            for d in found:
                self.assertEqual(d.instance_id, obj, "at %s" % name)
                self.assertTrue(d.has_pose_map)
                tx, ty = TRUTH[obj]
                error = math.hypot(d.pose_map.position.x - tx, d.pose_map.position.y - ty)
                self.assertLess(error, 0.05, "%s at (%.3f, %.3f), the truth (%.2f, %.2f)"
                                % (obj, d.pose_map.position.x, d.pose_map.position.y, tx, ty))

    def test_3_the_semantic_map_records_only_what_the_camera_saw(self):
        got = latest_evidence(self.kb)
        want = {("cereal", "table_1_south"): "true", ("coke", "table_1_south"): "false",
                ("coke", "table_2_west"): "true", ("cereal", "table_2_west"): "false"}
        self.assertEqual(got, want, "the evidence of %s" % self.kb)
        turned = [m for m in self.answers if self.at_viewpoint(m) == "table_1_south" and not m.detections]
        self.assertTrue(turned, "no answer to a frame turned away from table_1")
        ignored = self.rosout.lines.find(self.rosout.of("/semantic_map") + r".*reading ignored: from table_1_south: "
                                         r"table_1 is not in the camera's view.*outside the field of view")
        self.assertIsNotNone(ignored, "the turned frame is ignored with the reason; semantic_map said:\n"
                             + self.rosout.lines.text())


if __name__ == "__main__":
    rospy.init_node("check_sensor_bag")
    rostest.rosrun("objsearch", "check_sensor_bag", SensorBag, sys.argv)
