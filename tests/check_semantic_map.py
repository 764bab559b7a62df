#!/usr/bin/python3
"""rostest checker: semantic_map turns the readings of a recorded bag into evidence, saves it, and its beliefs
(topic object_beliefs and service get_room_prior) equal real ProbLog 2's answers on the saved knowledge base;
belief_markers draws those beliefs for rviz (object_belief_markers).

Private parameter: kb (the knowledge-base file the node writes). Real ProbLog: $OBJSEARCH_PROBLOG, else the
repository's .venv/bin/problog (`make venv`).
"""
import os
import re
import subprocess
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest
from objsearch_msgs.msg import BeliefArray
from objsearch_msgs.srv import GetRoomPrior
from visualization_msgs.msg import Marker, MarkerArray

EVIDENCE = re.compile(r"^evidence\(seen\((\w+),(\w+),(-?\d+),(-?\d+)\),(true|false)\)\.$")


def problog_binary():
    path = os.environ.get("OBJSEARCH_PROBLOG")
    if not path:
        tests = os.path.realpath(os.path.join(rospkg.RosPack().get_path("objsearch"), "tests"))
        path = os.path.join(os.path.dirname(tests), ".venv", "bin", "problog")
    if not os.access(path, os.X_OK):
        raise AssertionError("real ProbLog not found at %s: run `make venv` or set OBJSEARCH_PROBLOG" % path)
    return path


class CheckSemanticMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.kb = rospy.get_param("~kb")
        deadline = time.time() + 60
        cls.evidence = []
        while time.time() < deadline:
            if os.path.exists(cls.kb):
                with open(cls.kb) as f:
                    cls.evidence = [m.groups() for m in map(EVIDENCE.match, f.read().splitlines()) if m]
                if ("coke", "table_1_south") in {(e[0], e[1]) for e in cls.evidence if e[4] == "true"}:
                    break
            time.sleep(0.2)
        time.sleep(0.5)  # the beliefs are published right after the save
        cls.beliefs = rospy.wait_for_message("object_beliefs", BeliefArray, timeout=10.0)
        with open(cls.kb) as f:
            cls.program = f.read()

    def test_the_readings_became_timestamped_evidence(self):
        # Both readings fall in the same minute: the second (the coke seen) replaces the first for the coke.
        got = sorted((o, w, seen) for o, w, _now, _t, seen in self.evidence)
        self.assertEqual(got, [("cereal", "table_1_south", "false"), ("coke", "table_1_south", "true")])
        now = int(re.search(r"^now\((-?\d+)\)\.$", self.program, re.M).group(1))
        # The bag was recorded at 1797882491 s; the knowledge base counts minutes.
        self.assertEqual(now, 1797882491 // 60)

    def problog_marginals(self):
        with tempfile.NamedTemporaryFile("w", suffix=".pl", delete=False) as f:
            f.write(self.program + "\nquery(located(coke,kitchen,L)).\nquery(located(cereal,kitchen,L)).\n")
        out = subprocess.run([problog_binary(), f.name], capture_output=True, text=True, timeout=120)
        os.unlink(f.name)
        self.assertEqual(out.returncode, 0, out.stderr)
        answers = {}
        for line in out.stdout.splitlines():
            m = re.match(r"^\s*located\((\w+),kitchen,(\w+)\):\s*([0-9.e-]+)", line)
            if m:
                answers[(m.group(1), m.group(2))] = float(m.group(3))
        return answers

    def test_beliefs_equal_real_problogs_answers(self):
        expected = self.problog_marginals()
        self.assertEqual(self.beliefs.source, "semantic_map")
        by_object = {b.object: b for b in self.beliefs.beliefs if b.room == "kitchen"}
        self.assertEqual(sorted(by_object), ["cereal", "coke"])
        for name, b in by_object.items():
            self.assertEqual(list(b.locations), ["table_1", "table_2"])
            for place, p in zip(b.locations, b.probabilities):
                self.assertAlmostEqual(p, expected[(name, place)], places=6, msg="%s at %s" % (name, place))
            self.assertAlmostEqual(b.p_none, expected[(name, "none")], places=6, msg="%s none" % name)
            self.assertAlmostEqual(b.positions[0].x, 2.0, places=6)  # table_1's centre from the layout
        # The coke was seen at table_1 once and missed once: table_1 is now its most likely place.
        self.assertGreater(by_object["coke"].probabilities[0], max(by_object["coke"].probabilities[1],
                                                                   by_object["coke"].p_none))

    def test_the_service_answers_like_the_topic_and_names_what_it_does_not_know(self):
        rospy.wait_for_service("get_room_prior", timeout=10.0)
        ask = rospy.ServiceProxy("get_room_prior", GetRoomPrior)
        now = int(re.search(r"^now\((-?\d+)\)\.$", self.program, re.M).group(1))
        res = ask(room="kitchen", objects=["coke"], time=now)
        self.assertTrue(res.success, res.message)
        topic = [b for b in self.beliefs.beliefs if b.object == "coke"][0]
        self.assertEqual(list(res.beliefs[0].probabilities), list(topic.probabilities))
        self.assertAlmostEqual(res.volumes[0], 6.6, places=9)
        bad = ask(room="garage", objects=[], time=now)
        self.assertFalse(bad.success)
        self.assertIn("garage", bad.message)

    def test_the_markers_draw_the_beliefs(self):
        deadline = time.time() + 10
        while True:
            markers = rospy.wait_for_message("object_belief_markers", MarkerArray, timeout=10.0).markers
            labels = {m.text.split("\n")[0]: m for m in markers if m.ns == "labels"}
            coke = [b for b in self.beliefs.beliefs if b.object == "coke"][0]
            want = "coke %.2f" % coke.probabilities[0]
            if want in labels.get("table_1", Marker()).text or time.time() > deadline:
                break
            time.sleep(0.2)
        # All old markers go first; then a label per place and a bar per object and place.
        self.assertEqual(markers[0].action, Marker.DELETEALL)
        self.assertEqual(sorted(labels), ["table_1", "table_2"])
        self.assertIn(want, labels["table_1"].text)
        bars = [m for m in markers if m.ns == "bars"]
        self.assertEqual(len(bars), 4)
        heights = sorted(round(m.scale.z, 6) for m in bars)
        expected = sorted(round(max(p, 0.005), 6) for b in self.beliefs.beliefs for p in b.probabilities)
        self.assertEqual(heights, expected)
        for m in markers[1:]:
            self.assertEqual(m.header.frame_id, "map")


if __name__ == "__main__":
    rospy.init_node("check_semantic_map")
    rostest.rosrun("objsearch", "check_semantic_map", CheckSemanticMap)
