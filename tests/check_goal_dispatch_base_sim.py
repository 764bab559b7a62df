#!/usr/bin/python3
"""rostest checker: goal_dispatch drives our base_sim (the stand-in for move_base) on the kitchen map: a goal
behind the entrance is reached, a goal inside a table did not arrive (base_sim aborts it with a reason), a pose
in another frame is refused, a goal far away is cancelled, and a new goal replaces one in progress and arrives.
"""
import math
import time
import unittest

import rospy
import rostest
from goal_dispatch_client import Dispatch
from objsearch_msgs.msg import GoalReport


class CheckGoalDispatchBaseSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = Dispatch()

    def test_1_a_reachable_goal_arrives(self):
        r = self.d.expect(self, self.d.send(1.05, 0.9, math.pi / 2), GoalReport.ARRIVED, 30, "reached the goal")
        self.assertAlmostEqual(r.goal.pose.position.y, 0.9)

    def test_2_a_goal_inside_a_table_did_not_arrive(self):
        self.d.expect(self, self.d.send(4.5, 1.8), GoalReport.NOT_ARRIVED, 15, "aborted")

    def test_3_a_goal_in_another_frame_is_refused(self):
        self.d.publish(1.05, 0.5, frame="odom")
        self.d.expect(self, "", GoalReport.REJECTED, 5, "odom")

    def test_4_a_far_goal_is_cancelled(self):
        goal = self.d.send(5.5, 1.0)
        time.sleep(1.0)
        self.d.cancel(goal)
        self.d.expect(self, goal, GoalReport.CANCELLED, 5)

    def test_5_a_new_goal_replaces_the_one_in_progress(self):
        first = self.d.send(5.5, 1.0)
        time.sleep(1.0)
        second = self.d.send(1.05, 0.9, math.pi / 2)
        self.d.expect(self, first, GoalReport.REPLACED, 2, second)
        self.d.expect(self, second, GoalReport.ARRIVED, 30)


if __name__ == "__main__":
    rospy.init_node("check_goal_dispatch_base_sim")
    rostest.rosrun("objsearch", "check_goal_dispatch_base_sim", CheckGoalDispatchBaseSim)
