#!/usr/bin/python3
"""rostest checker: the POMDP-IR loop over ROS ends with committed answers that are the truth, the robot took
them from real views, the semantic map, fed the same reports, agrees, the rviz markers show the answers, and the
planner's result line (its log, /rosout) names every object it committed with the place, and every detector
report is stamped in a frame tf knows (issue #20 item 7).

Private parameters: truth (object -> place); commit_all (default false): every object of truth must be committed
(to its place), not only those committed be right; timeout (s, default 200): how long to wait for the planner's
answers.
"""
import os
import re
import sys
import unittest

import rospy
import rostest
from objsearch_msgs.msg import BeliefArray, DetectionArray
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402


class TfTree:
    """The frames /tf and /tf_static have named: each child's parent and the times it was published at."""

    def __init__(self):
        self.parent = {}  # child -> parent
        self.stamps = {}  # child -> [stamp seconds] (dynamic transforms)
        self.static = set()

    def add(self, msg, static=False):
        for t in msg.transforms:
            child, parent = t.child_frame_id.lstrip("/"), t.header.frame_id.lstrip("/")
            self.parent[child] = parent
            if static:
                self.static.add(child)
            else:
                self.stamps.setdefault(child, []).append(t.header.stamp.to_sec())

    def frames(self):
        return sorted(set(self.parent) | set(self.parent.values()))

    def why_not_in_map(self, frame, when, within=0.5):
        """None when the chain of transforms from `frame` up to `map` exists, each hop published within `within`
        seconds of `when` (or static); else what is missing."""
        frame = frame.lstrip("/")
        seen = set()
        while frame != "map":
            if frame not in self.parent or frame in seen:
                return "no transform names %r as its child (it is not a frame of tf)" % frame
            if frame not in self.static and not any(abs(t - when) <= within for t in self.stamps[frame]):
                return "no transform %s -> %s within %.1f s of the report" % (self.parent[frame], frame, within)
            seen.add(frame)
            frame = self.parent[frame]
        return None


class CheckRoomPlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.truth = rospy.get_param("~truth")
        cls.commit_all = rospy.get_param("~commit_all", False)
        cls.rosout = watch.Rosout()
        cls.tf = TfTree()
        rospy.Subscriber("/tf", TFMessage, cls.tf.add)
        rospy.Subscriber("/tf_static", TFMessage, lambda m: cls.tf.add(m, static=True))
        cls.reports = []
        rospy.Subscriber("detections", DetectionArray, cls.reports.append)
        cls.planner = rospy.wait_for_message("planner_beliefs", BeliefArray,
                                             timeout=rospy.get_param("~timeout", 200.0))
        rospy.sleep(1.0)
        cls.map = rospy.wait_for_message("object_beliefs", BeliefArray, timeout=10.0)

    def test_committed_answers_are_the_truth(self):
        self.assertEqual(self.planner.source, "pomdp_ir/kitchen")
        committed = {b.object: b.committed for b in self.planner.beliefs if b.committed}
        self.assertTrue(committed, "the planner committed to no object: %s" % self.planner)
        for obj, place in committed.items():
            self.assertEqual(place, self.truth[obj], obj)
        if self.commit_all:
            self.assertEqual(committed, self.truth, "every object committed at its true place")
        for b in self.planner.beliefs:
            total = sum(b.probabilities) + b.p_none
            self.assertAlmostEqual(total, 1.0, places=9)

    def test_the_robot_looked_before_answering(self):
        self.assertGreater(self.planner.step, 0)
        self.assertTrue(self.reports, "no detector report was published")
        places = {d.instance_id for r in self.reports for d in r.detections}
        for obj, place in self.truth.items():
            committed = [b for b in self.planner.beliefs if b.object == obj and b.committed]
            if committed:
                self.assertIn(obj, places, "%s committed without ever being reported" % obj)

    def test_the_semantic_map_agrees(self):
        beliefs = {b.object: b for b in self.map.beliefs if b.room == "kitchen"}
        for b in self.planner.beliefs:
            if b.committed and b.committed != "none":
                m = beliefs[b.object]
                p = m.probabilities[list(m.locations).index(b.committed)]
                self.assertGreater(p, 0.9, "the semantic map's P(%s at %s)" % (b.object, b.committed))

    def test_the_rviz_markers_mark_the_committed_answers(self):
        markers = rospy.wait_for_message("planner_belief_markers", MarkerArray, timeout=10.0).markers
        labels = {m.text.split("\n")[0]: m.text for m in markers if m.ns == "labels"}
        marked = 0
        for b in self.planner.beliefs:
            if b.committed and b.committed != "none":
                p = b.probabilities[list(b.locations).index(b.committed)]
                self.assertIn("%s %.2f (answer)" % (b.object, p), labels[b.committed])
                marked += 1
        self.assertEqual(marked, sum(m.text.count("(answer)") for m in markers))

    def test_every_report_is_in_a_frame_tf_knows(self):
        self.assertTrue(self.reports, "no detector report was published")
        unknown = ["%r at %.2f: %s" % (r.header.frame_id, r.header.stamp.to_sec(), why) for r in self.reports
                   for why in [self.tf.why_not_in_map(r.header.frame_id, r.header.stamp.to_sec())] if why]
        self.assertEqual(unknown, [], "%d of %d reports are in a frame tf cannot place in map (tf's frames: %s):\n%s"
                         % (len(unknown), len(self.reports), self.tf.frames(), "\n".join(unknown[:3])))

    def test_the_result_line_names_each_committed_object_and_its_place(self):
        committed = [(b.object, b.committed) for b in self.planner.beliefs if b.committed]
        self.assertTrue(committed)
        pattern = self.rosout.of("/room_planner") + "".join(
            r"(?=.*\b%s\b.*\b%s\b)" % (re.escape(o), re.escape(p)) for o, p in committed)
        line = self.rosout.lines.find(pattern)
        self.assertIsNotNone(line, "no line of room_planner names %s; its lines:\n%s" % (
            ", ".join("%s at %s" % c for c in committed),
            "\n".join(s for _, s in self.rosout.lines.since() if s.split(" ")[1:2] == ["/room_planner:"])))


if __name__ == "__main__":
    rospy.init_node("check_room_planner")
    rostest.rosrun("objsearch", "check_room_planner", CheckRoomPlanner)
