#!/usr/bin/python3
"""rostest checker: what base_sim drops, it says, in its log and on the terminal (issue #20 item 7): under
`roslaunch objsearch sim.launch` (started by the checker against this test's master, its terminal read), a second
goal with the id of the goal in progress, and a cancel of an id no goal has, each give a log line (/rosout) naming
the id, shown on the terminal too (they used to be dropped without a word, and base_sim's lines went only to its
log file)."""
import math
import os
import re
import sys
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatusArray
from move_base_msgs.msg import MoveBaseActionGoal

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import watch  # noqa: E402


def goal(goal_id, x, y):
    g = MoveBaseActionGoal()
    g.header.stamp = rospy.Time.now()
    g.goal_id.id = goal_id
    g.goal_id.stamp = rospy.Time.now()
    g.goal.target_pose.header.frame_id = "map"
    g.goal.target_pose.pose.position.x = x
    g.goal.target_pose.pose.position.y = y
    g.goal.target_pose.pose.orientation.z = math.sin(math.pi / 4)
    g.goal.target_pose.pose.orientation.w = math.cos(math.pi / 4)
    return g


class BaseSimTerminal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rosout = watch.Rosout()
        cls.sim = watch.Process(["roslaunch", "objsearch", "sim.launch"])
        rospy.wait_for_message("move_base/status", GoalStatusArray, timeout=60)
        cls.goals = rospy.Publisher("move_base/goal", MoveBaseActionGoal, queue_size=10)
        cls.cancel = rospy.Publisher("move_base/cancel", GoalID, queue_size=10)
        for pub in (cls.goals, cls.cancel):
            if not watch.wait_until(lambda: pub.get_num_connections() > 0, 30):
                raise AssertionError("base_sim does not subscribe to %s" % pub.resolved_name)
        time.sleep(1.0)  # the map reaches base_sim

    @classmethod
    def tearDownClass(cls):
        cls.sim.stop()

    def said(self, goal_id, t1, what):
        """Asserts that base_sim logged a line naming `goal_id` since t1 and that the terminal shows it."""
        logged = self.rosout.lines.wait_for(self.rosout.of("/base_sim") + ".*" + re.escape(goal_id), 5.0, t1)
        self.assertIsNotNone(logged, "%s: base_sim logged nothing naming it; its log lines since:\n%s"
                             % (what, self.rosout.lines.text(t1)))
        shown = self.sim.out.wait_for(re.escape(goal_id), 5.0, t1)
        self.assertIsNotNone(shown, "%s: logged (%s) but not shown on the terminal, which showed:\n%s"
                             % (what, logged[1], self.sim.out.text()))
        print("base_sim_terminal: %s" % shown[1])

    def test_1_a_duplicate_goal_id_is_logged_and_shown_on_the_terminal(self):
        self.goals.publish(goal("dup-1", 5.5, 1.8))  # the far side of the kitchen: still in progress below
        time.sleep(1.0)
        t1 = time.time()
        self.goals.publish(goal("dup-1", 2.0, 1.6))
        self.said("dup-1", t1, "a second goal with the id dup-1 of the goal in progress")

    def test_2_a_cancel_of_an_unknown_id_is_logged_and_shown_on_the_terminal(self):
        t1 = time.time()
        self.cancel.publish(GoalID(id="no-such-goal"))
        self.said("no-such-goal", t1, "a cancel of the unknown id no-such-goal")


if __name__ == "__main__":
    rospy.init_node("check_base_sim_terminal")
    rostest.rosrun("objsearch", "check_base_sim_terminal", BaseSimTerminal, sys.argv)
