#!/usr/bin/python3
"""rostest checker: Ctrl-C on `roslaunch objsearch kitchen_search.launch` ends every node within 2 s, while the
planner is in the middle of its search (waiting for move_base), and every node unregisters from the master; a
lone room_planner waiting for a move_base that never comes ends on SIGTERM within 1 s (as under `rosrun`); and a
lone semantic_map ends on SIGINT within 1 s and leaves no topic or service of its own at the master (issue #20
item 7: checked on its own, so that no other node's slow exit hides it).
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


def seconds_to_end(process, sig, timeout):
    """Sends `sig` to `process` and returns the seconds it took to end, or None when it still ran after `timeout`."""
    t0 = time.time()
    os.kill(process.pid, sig)
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return time.time() - t0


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
            took = seconds_to_end(planner, signal.SIGTERM, 30)
        finally:
            if planner.poll() is None:
                planner.kill()
        note("ctrl_c: a room_planner waiting for move_base ended %s after SIGTERM"
             % ("%.2f s" % took if took is not None else "not within 30 s"))
        self.assertIsNotNone(took, "room_planner still ran 30 s after SIGTERM")
        self.assertLessEqual(took, 1.0, "SIGTERM took %.2f s" % took)
        self.assertNotIn("/lone_planner", registered())

    def test_sigint_ends_a_lone_semantic_map_and_it_unregisters(self):
        here = os.path.dirname(os.path.realpath(__file__))
        kb = os.path.join(tempfile.mkdtemp(prefix="ctrl_c-"), "kb.pl")
        node = subprocess.Popen(["rosrun", "objsearch", "semantic_map", os.path.join(here, "..", "maps", "kitchen.pl"),
                                 "__name:=lone_map", "_kb:=" + kb], stdout=subprocess.DEVNULL,
                                stderr=subprocess.STDOUT, start_new_session=True)
        try:
            self.assertTrue(wait_until(lambda: "/lone_map" in registered(), 30), "semantic_map did not start")
            rospy.wait_for_message("/object_beliefs", rospy.AnyMsg, timeout=30)
            took = seconds_to_end(node, signal.SIGINT, 10)
        finally:
            if node.poll() is None:
                node.kill()
                node.wait()
        state = rosgraph.Master("/check_ctrl_c").getSystemState()
        left = sorted("%s %s" % (kind, name) for kind, entries in zip(("publishes", "subscribes", "serves"), state)
                      for name, nodes in entries if "/lone_map" in nodes)
        note("ctrl_c: a lone semantic_map ended %s after SIGINT, leaving %d registrations at the master"
             % ("%.2f s" % took if took is not None else "not within 10 s", len(left)))
        self.assertEqual(left, [], "semantic_map ended (exit status %s) but the master still lists for /lone_map: %s"
                         % (node.returncode, ", ".join(left)))
        self.assertIsNotNone(took, "semantic_map still ran 10 s after SIGINT")
        self.assertLessEqual(took, 1.0, "SIGINT took %.2f s" % took)


if __name__ == "__main__":
    rospy.init_node("check_ctrl_c")
    rostest.rosrun("objsearch", "check_ctrl_c", CtrlC, sys.argv)
