#!/usr/bin/python3
"""rostest checker: the running semantic_map checks a reading item by item (issue #20 item 2). Each reading is
sent on `detections` from its own viewpoint, and the knowledge-base file must then hold exactly the evidence the
good items give, from that viewpoint:
- an unknown name in `searched` is refused by name, the other objects are recorded (it used to throw the whole
  reading away);
- a detection by class only (empty instance_id) counts as a sighting of the room's one instance of that class
  (it used to be recorded as "not seen");
- a class in `searched` stands for its instance;
- a detection with an unknown instance_id is refused by name, the rest recorded;
and two of item 7's: a reading stamped 0 is recorded at the present and its log line says at which time (it used
to say "at 0"), and the beliefs on object_beliefs name each object's class (object_class used to be empty);
and issue #15's: a reading counts only for the place in the camera's view (a reading taken at a viewpoint while
the camera looks away is ignored with the reason; an optical frame looks along its z axis), and a detection
located on another place than the one in view is refused by name, the rest of the reading recorded.

Private parameter: kb (the knowledge-base file the node writes)."""
import math
import os
import re
import sys
import time
import unittest

import rospy
import rostest
from objsearch_msgs.msg import BeliefArray, Detection, DetectionArray

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402

EVIDENCE = re.compile(r"^evidence\(seen\((\w+),(\w+),-?\d+,-?\d+\),(true|false)\)\.$", re.M)
TIMED = re.compile(r"^evidence\(seen\((\w+),(\w+),-?\d+,(-?\d+)\),(true|false)\)\.$", re.M)
SECONDS_PER_UNIT = 60  # semantic_map.launch's default
CLASSES = {"coke": "sodacan", "cereal": "cereal_box"}  # maps/objects.pl
# The kitchen's viewpoints (maps/kitchen.layout.yaml: x, y, yaw facing the table): one per reading, so that the
# readings' evidence is apart.
VIEWPOINTS = {"table_1_south": (2.0, 1.6, math.pi / 2), "table_1_north": (2.0, 3.4, -math.pi / 2),
              "table_2_west": (3.5, 1.8, 0.0), "table_2_east": (5.5, 1.8, math.pi)}


def quaternion_product(a, b):
    """a * b of quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def sensor_orientation(yaw, optical):
    """The orientation (x, y, z, w) of a sensor heading `yaw`: a body frame (x ahead), or an optical frame (z ahead,
    x right, y down; REP 103)."""
    turn = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    return quaternion_product(turn, (-0.5, 0.5, -0.5, 0.5)) if optical else turn


def detection(object_class, instance_id):
    d = Detection(object_class=object_class, instance_id=instance_id, confidence=0.9, detector="readings")
    d.pose_sensor.orientation.w = 1.0
    d.pose_map.orientation.w = 1.0
    return d


class Readings(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.kb = rospy.get_param("~kb")
        cls.rosout = watch.Rosout()
        rospy.wait_for_message("object_beliefs", BeliefArray, timeout=60)
        cls.pub = rospy.Publisher("detections", DetectionArray, queue_size=10)
        if not watch.wait_until(lambda: cls.pub.get_num_connections() > 0, 30):
            raise AssertionError("semantic_map does not subscribe to detections")
        time.sleep(1.0)  # /rosout connects too

    def evidence(self):
        if not os.path.exists(self.kb):
            return []
        with open(self.kb) as f:
            return EVIDENCE.findall(f.read())

    def send(self, viewpoint, searched, detections, stamp=None, turn=0.0, optical=False):
        """Sends one reading from `viewpoint` facing its table (turned by `turn` rad; stamped now unless `stamp` is
        given; in base_link, or in an optical frame); the evidence from there at the newest time recorded there,
        once the file changed (or after 5 s)."""
        before = self.evidence()
        msg = DetectionArray(searched=searched, detections=detections, has_sensor_pose_map=True)
        msg.header.stamp = rospy.Time.now() if stamp is None else stamp
        msg.header.frame_id = "camera_rgb_optical_frame" if optical else "base_link"
        x, y, yaw = VIEWPOINTS[viewpoint]
        msg.sensor_pose_map.position.x, msg.sensor_pose_map.position.y = x, y
        o = msg.sensor_pose_map.orientation
        o.x, o.y, o.z, o.w = sensor_orientation(yaw + turn, optical)
        t0 = time.time()
        self.pub.publish(msg)
        watch.wait_until(lambda: self.evidence() != before, 5.0)
        time.sleep(0.3)  # the log lines of the reading
        # What the file holds from `viewpoint` at the newest time recorded there: this reading. (An earlier
        # test's reading from the same viewpoint stays beside it when the two fall in different time units.)
        with open(self.kb) if os.path.exists(self.kb) else open(os.devnull) as f:
            here = [(o, int(t), seen) for o, w, t, seen in TIMED.findall(f.read()) if w == viewpoint]
        newest = max((t for _, t, _ in here), default=None)
        got = sorted((o, seen) for o, t, seen in here if t == newest)
        return got, t0

    def said(self, name, t0):
        """semantic_map's log lines since t0 that name `name`."""
        return self.rosout.lines.find(self.rosout.of("/semantic_map") + r".*\b%s\b" % re.escape(name), t0)

    def test_1_an_unknown_searched_name_leaves_the_rest_of_the_reading(self):
        got, t0 = self.send("table_1_south", ["coke", "cereal", "unicorn"], [detection("sodacan", "coke")])
        self.assertEqual(got, [("cereal", "false"), ("coke", "true")],
                         "one unknown name in searched: the good items must be recorded")
        self.assertIsNotNone(self.said("unicorn", t0), "the unknown name is refused by name in the log; it said:\n"
                             + self.rosout.lines.text(t0))

    def test_2_a_class_only_detection_counts_for_the_rooms_one_instance(self):
        got, _ = self.send("table_2_west", ["coke", "cereal"], [detection("cereal_box", "")])
        self.assertEqual(got, [("cereal", "true"), ("coke", "false")],
                         "a cereal_box detected by class only is the kitchen's one cereal box, seen")

    def test_3_a_searched_class_stands_for_its_instance(self):
        got, _ = self.send("table_1_north", ["sodacan"], [detection("sodacan", "coke")])
        self.assertEqual(got, [("coke", "true")], "searched sodacan: the kitchen's sodacan is the coke")

    def test_4_an_unknown_instance_name_is_refused_by_name(self):
        got, t0 = self.send("table_2_east", ["coke", "cereal"],
                            [detection("sodacan", "coke"), detection("sodacan", "unicorn_7")])
        self.assertEqual(got, [("cereal", "false"), ("coke", "true")])
        self.assertIsNotNone(self.said("unicorn_7", t0), "the unknown instance is refused by name in the log; it "
                             "said:\n" + self.rosout.lines.text(t0))

    def test_5_a_zero_stamp_is_recorded_at_the_present_and_said_so(self):
        present = int(time.time() // SECONDS_PER_UNIT)
        got, t0 = self.send("table_1_south", ["coke", "cereal"], [detection("cereal_box", "cereal")],
                            stamp=rospy.Time(0))
        self.assertEqual(got, [("cereal", "true"), ("coke", "false")])
        with open(self.kb) as f:
            times = {int(t) for o, w, t, seen in TIMED.findall(f.read()) if w == "table_1_south" and seen == "true"}
        self.assertTrue(times and all(abs(t - present) <= 1 for t in times),
                        "stamp 0 is the present (%d), recorded at %s" % (present, sorted(times)))
        line = self.rosout.lines.find(self.rosout.of("/semantic_map") + r".*table_1_south.*cereal", t0)
        self.assertIsNotNone(line, "no log line for the reading; it said:\n" + self.rosout.lines.text(t0))
        self.assertIn(str(max(times)), line[1], "the log line names the time the reading was recorded at")

    def test_6_the_beliefs_name_each_objects_class(self):
        beliefs = rospy.wait_for_message("object_beliefs", BeliefArray, timeout=10).beliefs
        self.assertEqual(sorted((b.object, b.object_class) for b in beliefs),
                         sorted(CLASSES.items()), "object_class of every belief on object_beliefs")

    def test_7_a_reading_looking_away_from_the_table_is_ignored(self):
        before = self.evidence()
        _, t0 = self.send("table_2_west", ["coke", "cereal"], [], turn=math.pi, optical=True)
        self.assertEqual(self.evidence(), before, "turned away from table_2, the camera searched nothing there")
        line = self.rosout.lines.wait_for(self.rosout.of("/semantic_map") + r".*table_2 is not in the camera's view"
                                          r".*outside the field of view", 5.0, t0)
        self.assertIsNotNone(line, "the reading is ignored with the reason; it said:\n" + self.rosout.lines.text(t0))
        # The same reading facing the table, in the optical frame (z ahead), is recorded.
        got, t0 = self.send("table_2_west", ["coke", "cereal"], [detection("sodacan", "coke")], optical=True)
        line = self.rosout.lines.wait_for(self.rosout.of("/semantic_map") + r".*from table_2_west .*coke seen",
                                          5.0, t0)
        self.assertIsNotNone(line, "facing table_2 in the optical frame: recorded; it said:\n"
                             + self.rosout.lines.text(t0))
        self.assertIn(("coke", "true"), got)

    def test_8_a_detection_on_another_place_is_refused_and_the_rest_recorded(self):
        on_table_1 = detection("sodacan", "coke")
        on_table_1.pose_map.position.x, on_table_1.pose_map.position.y = 2.0, 2.5
        on_table_1.has_pose_map = True
        _, t0 = self.send("table_2_east", ["coke", "cereal"], [on_table_1])
        refused = self.rosout.lines.wait_for(self.rosout.of("/semantic_map") + r".*refused detection of coke.*"
                                             r"on table_1, not on table_2", 5.0, t0)
        self.assertIsNotNone(refused, "the detection on table_1 is refused by name; it said:\n"
                             + self.rosout.lines.text(t0))
        line = self.rosout.lines.wait_for(self.rosout.of("/semantic_map") + r".*from table_2_east .*: cereal not seen$",
                                          5.0, t0)
        self.assertIsNotNone(line, "cereal is recorded, coke left out; it said:\n" + self.rosout.lines.text(t0))


if __name__ == "__main__":
    rospy.init_node("check_semantic_map_readings")
    rostest.rosrun("objsearch", "check_semantic_map_readings", Readings, sys.argv)
