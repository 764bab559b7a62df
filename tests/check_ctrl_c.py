#!/usr/bin/python3
"""rostest checker: Ctrl-C on `roslaunch objsearch kitchen_search.launch` ends every node within 2 s, while the
planner is in the middle of its search (waiting for move_base), and every node unregisters from the master; and
a lone room_planner waiting for a move_base that never comes ends on SIGTERM within 1 s (as under `rosrun`).
The measured seconds are printed (and written to $ROS_HOME/ctrl_c.txt)."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rospy
import rostest

NODES = {"/map_server", "/base_sim", "/semantic_map", "/object_belief_markers", "/camera_sim", "/room_planner",
         "/planner_belief_markers"}
LOG = os.path.join(os.environ.get("ROS_HOME", tempfile.gettempdir()), "ctrl_c.txt")


def registered():
    """Every node name with a publication, subscription or service at the master."""
    state = rosgraph.Master("/check_ctrl_c").getSystemState()
    return {n for kind in state for _, nodes in kind for n in nodes}


def wait_until(cond, timeout, step=0.1):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return True
        time.sleep(step)
    return cond()


def note(line):
    print(line)
    with open(LOG, "a") as f:
        f.write(line + "\n")


class CtrlC(unittest.TestCase):
    def test_ctrl_c_on_kitchen_search_ends_every_node_within_2_s(self):
        kb = os.path.join(tempfile.mkdtemp(prefix="ctrl_c-"), "kb.pl")
        launch = subprocess.Popen(["roslaunch", "objsearch", "kitchen_search.launch", "kb:=" + kb],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            self.assertTrue(wait_until(lambda: NODES <= registered(), 60),
                            "not every node came up: missing %s" % (NODES - registered()))
            # The planner's first goal: it is now waiting for move_base's result.
            goal = rospy.wait_for_message("/move_base/goal", rospy.AnyMsg, timeout=60)
            self.assertIsNotNone(goal)
            time.sleep(1.0)
            t0 = time.time()
            os.kill(launch.pid, signal.SIGINT)
            launch.wait(timeout=30)
            took = time.time() - t0
        finally:
            if launch.poll() is None:
                os.killpg(launch.pid, signal.SIGKILL)
        note("ctrl_c: roslaunch kitchen_search.launch ended %.2f s after SIGINT" % took)
        self.assertLessEqual(took, 2.0, "Ctrl-C took %.2f s" % took)
        left = registered() & NODES
        self.assertEqual(left, set(), "still registered at the master after Ctrl-C: %s" % left)

    def test_sigterm_ends_a_planner_waiting_for_move_base_within_1_s(self):
        here = os.path.dirname(os.path.realpath(__file__))
        kb = os.path.join(tempfile.mkdtemp(prefix="ctrl_c-"), "kb.pl")
        planner = subprocess.Popen(["rosrun", "objsearch", "room_planner", os.path.join(here, "..", "maps", "kitchen.pl"),
                                    "__name:=lone_planner", "_kb:=" + kb], stdout=subprocess.DEVNULL,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        try:
            self.assertTrue(wait_until(lambda: "/lone_planner" in registered(), 30), "room_planner did not start")
            time.sleep(2.0)
            self.assertIsNone(planner.poll(), "room_planner ended without move_base")
            t0 = time.time()
            os.kill(planner.pid, signal.SIGTERM)
            planner.wait(timeout=30)
            took = time.time() - t0
        finally:
            if planner.poll() is None:
                planner.kill()
        note("ctrl_c: a room_planner waiting for move_base ended %.2f s after SIGTERM" % took)
        self.assertLessEqual(took, 1.0, "SIGTERM took %.2f s" % took)
        self.assertNotIn("/lone_planner", registered())


if __name__ == "__main__":
    rospy.init_node("check_ctrl_c")
    rostest.rosrun("objsearch", "check_ctrl_c", CtrlC, sys.argv)
