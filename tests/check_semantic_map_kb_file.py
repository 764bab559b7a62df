#!/usr/bin/python3
"""rostest checker: which knowledge base a run continues is the user's choice and is said (issue #20 item 5).
The checker starts the launch files itself (roslaunch against this test's master, each with its own $ROS_HOME)
and reads their terminals:
1. `semantic_map.launch kb:=NAME` says at start which file it uses and that it holds no observations yet; a
   relative NAME is in $ROS_HOME.
2. `kitchen_search.launch kb:=FILE` on a file with evidence says at start that it continues FILE and how many
   observations it holds (the count in the file).
3. `kitchen_search.launch kb:=FILE fresh:=true` starts a new knowledge base and keeps the old file as FILE.old.
4. Two semantic maps in namespaces /robot1 and /robot2 with the default file keep their evidence apart.
"""
import math
import os
import re
import shutil
import signal
import sys
import tempfile
import unittest

import rosgraph
import rospy
import rostest
from objsearch_msgs.msg import Detection, DetectionArray

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402

EVIDENCE = re.compile(r"^evidence\(seen\((\w+),(\w+),-?\d+,-?\d+\),(true|false)\)\.$", re.M)
# A good reading from table_1_south: the coke seen, the cereal not.
GOOD = {("coke", "table_1_south", "true"), ("cereal", "table_1_south", "false")}
# Seconds a run may take to end after SIGINT before it is killed (roslaunch itself escalates to SIGTERM and SIGKILL
# of a node that ignores SIGINT within about 17 s: no node is left behind to disturb the next test).
STOP = 20.0


def evidence(path):
    if not os.path.exists(path):
        return set()
    with open(path) as f:
        return set(EVIDENCE.findall(f.read()))


def launch(home, *args, ns=None):
    env = dict(os.environ, ROS_HOME=home)
    if ns:
        env["ROS_NAMESPACE"] = ns
    return watch.Process(["roslaunch", "objsearch"] + list(args), env=env)


def subscribers(topic):
    """The nodes the master lists as subscribers of `topic`."""
    _, subs, _ = rosgraph.Master("/check_semantic_map_kb_file").getSystemState()
    name = rospy.resolve_name(topic)
    return next((nodes for t, nodes in subs if t == name), [])


def reading(topic, x, y, yaw, searched, seen, node):
    """Sends one reading from (x, y), facing `yaw` (rad), that detects the instances `seen`, once `node`
    subscribes to `topic` and this publisher is connected to every subscriber."""
    pub = rospy.Publisher(topic, DetectionArray, queue_size=1)
    up = watch.wait_until(lambda: node in subscribers(topic) and pub.get_num_connections() >= len(subscribers(topic)),
                          60)
    if not up:
        raise AssertionError("%s does not subscribe to %s (subscribers: %s)" % (node, topic, subscribers(topic)))
    msg = DetectionArray(searched=searched, has_sensor_pose_map=True)
    msg.header.stamp = rospy.Time.now()
    msg.header.frame_id = "base_link"
    msg.sensor_pose_map.position.x, msg.sensor_pose_map.position.y = x, y
    msg.sensor_pose_map.orientation.z = math.sin(yaw / 2)
    msg.sensor_pose_map.orientation.w = math.cos(yaw / 2)
    for name in seen:
        d = Detection(instance_id=name, confidence=0.9, detector="kb_file")
        d.pose_sensor.orientation.w = d.pose_map.orientation.w = 1.0
        msg.detections.append(d)
    pub.publish(msg)
    return pub


def good_reading(node, topic="/detections"):
    return reading(topic, 2.0, 1.6, math.pi / 2, ["coke", "cereal"], ["coke"], node)  # table_1_south


def observations(line):
    """The number of observations a start line states ("no observations" is 0)."""
    m = re.search(r"\b(no|\d+) observations?\b", line)
    if m is None:
        return None
    return 0 if m.group(1) == "no" else int(m.group(1))


class KnowledgeBaseFile(unittest.TestCase):
    def setUp(self):
        self.home = tempfile.mkdtemp(prefix="kb_file-")
        self.running = []
        self.pubs = []  # kept until the test ends: unregistering right after publishing can lose the message

    def tearDown(self):
        for pub in self.pubs:
            pub.unregister()
        for p in reversed(self.running):
            p.stop(signal.SIGINT, timeout=STOP)
        shutil.rmtree(self.home, ignore_errors=True)

    def start(self, *args, ns=None):
        p = launch(self.home, *args, ns=ns)
        self.running.append(p)
        return p

    def stop(self, p):
        p.stop(signal.SIGINT, timeout=STOP)
        self.running.remove(p)

    def start_line(self, p, name):
        """The line the run says at start naming the knowledge-base file `name` and a number of observations."""
        found = p.out.wait_for(r"%s.*observation|observation.*%s" % (re.escape(name), re.escape(name)), 60)
        self.assertIsNotNone(found, "nothing on the terminal names the knowledge base %s with its observations; "
                                    "the terminal showed:\n%s" % (name, p.out.text()))
        return found[1]

    def seeded(self, name):
        """A knowledge base with the good reading's evidence, written by a semantic_map run under rosrun."""
        path = os.path.join(self.home, name)
        p = watch.Process(["rosrun", "objsearch", "semantic_map", os.path.join(self.share(), "maps", "kitchen.pl"),
                           "__name:=seeding_semantic_map", "_kb:=" + path])
        self.running.append(p)
        self.pubs.append(good_reading("/seeding_semantic_map"))
        self.assertTrue(watch.wait_until(lambda: evidence(path) == GOOD, 15),
                        "seeding %s failed:\n%s" % (path, p.out.text()))
        self.stop(p)
        return path

    @staticmethod
    def share():
        import rospkg
        return rospkg.RosPack().get_path("objsearch")

    def test_1_semantic_map_launch_says_which_file_it_starts(self):
        p = self.start("semantic_map.launch", "kb:=runs.pl")
        line = self.start_line(p, "runs.pl")
        self.assertEqual(observations(line), 0, "a new knowledge base holds no observations: " + line)
        self.pubs.append(good_reading("/semantic_map"))
        path = os.path.join(self.home, "runs.pl")
        self.assertTrue(watch.wait_until(lambda: evidence(path) == GOOD, 15),
                        "kb:=runs.pl is $ROS_HOME/runs.pl: it holds %s" % sorted(evidence(path)))

    def test_2_kitchen_search_says_which_file_it_continues_and_how_many_observations(self):
        path = self.seeded("earlier.pl")
        p = self.start("kitchen_search.launch", "kb:=" + path)
        line = self.start_line(p, path)
        self.assertEqual(observations(line), len(GOOD), "the file holds %d observations: %s" % (len(GOOD), line))

    def test_3_fresh_on_kitchen_search_starts_anew_and_keeps_the_old_file(self):
        path = self.seeded("earlier.pl")
        p = self.start("kitchen_search.launch", "kb:=" + path, "fresh:=true")
        old = path + ".old"
        self.assertTrue(watch.wait_until(lambda: os.path.exists(old), 60),
                        "fresh:=true keeps the old knowledge base as %s: there is no such file (folder: %s); the "
                        "terminal showed:\n%s" % (old, sorted(os.listdir(self.home)), p.out.text()))
        self.assertEqual(evidence(old), GOOD, "the old knowledge base is kept as %s" % old)
        line = self.start_line(p, path)
        self.assertEqual(observations(line), 0, "fresh:=true starts with no observations: " + line)

    def test_4_namespaced_semantic_maps_on_the_default_file_keep_apart(self):
        for ns in ("robot1", "robot2"):
            self.start("semantic_map.launch", ns=ns)
        self.pubs.append(good_reading("/robot1/semantic_map", "/robot1/detections"))
        self.pubs.append(reading("/robot2/detections", 3.5, 1.8, 0.0, ["coke", "cereal"], ["cereal"],
                                  "/robot2/semantic_map"))  # table_2_west
        theirs = {"robot1": GOOD, "robot2": {("coke", "table_2_west", "false"), ("cereal", "table_2_west", "true")}}

        def files():
            return {f: evidence(os.path.join(self.home, f)) for f in os.listdir(self.home) if f.endswith(".pl")}

        def holders(ev):
            return sorted(f for f, e in files().items() if ev <= e)

        watch.wait_until(lambda: all(holders(ev) for ev in theirs.values()), 15)
        for ns, ev in theirs.items():
            self.assertEqual(len(holders(ev)), 1, "%s's evidence is in one file of $ROS_HOME, not %s (files: %s)"
                             % (ns, holders(ev), files()))
        self.assertNotEqual(holders(theirs["robot1"]), holders(theirs["robot2"]),
                            "the two namespaces' knowledge bases are one file, %s (files: %s)"
                            % (holders(theirs["robot1"]), files()))


if __name__ == "__main__":
    rospy.init_node("check_semantic_map_kb_file")
    rostest.rosrun("objsearch", "check_semantic_map_kb_file", KnowledgeBaseFile, sys.argv)
