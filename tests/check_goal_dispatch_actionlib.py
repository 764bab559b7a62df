#!/usr/bin/python3
"""rostest checker: goal_dispatch against a real move_base-interface server (tests/move_base_test_server.py,
Debian's actionlib.SimpleActionServer): every outcome of objsearch_msgs/GoalReport, from the server's answers
(succeeded, aborted, rejected, preempted by itself), from the client's requests (cancel by id and of the goal
in progress, a new goal replacing the one in progress, a goal timeout), from a goal refused before sending (a
pose in another frame), and from the server dying mid-goal and coming back (roslaunch respawns it).

Run with goal_dispatch's ~goal_timeout 5 s and ~status_timeout 1.5 s (tests/goal_dispatch_actionlib.test).
"""
import time
import unittest

import rospy
import rostest
from goal_dispatch_client import Dispatch
from objsearch_msgs.msg import GoalReport

SUCCEED, ABORT, REJECT, HOLD, DIE, SELF_PREEMPT = 1, 2, 3, 4, 5, 6


class CheckGoalDispatchActionlib(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = Dispatch()

    def test_1_a_succeeded_goal_arrives(self):
        r = self.d.expect(self, self.d.send(SUCCEED), GoalReport.ARRIVED, 20, "reached the goal (test server)")
        self.assertGreater(r.elapsed, 0.4)
        self.assertAlmostEqual(r.goal.pose.position.x, SUCCEED)
        self.assertEqual(r.goal.header.frame_id, "map")

    def test_2_an_aborted_goal_did_not_arrive(self):
        self.d.expect(self, self.d.send(ABORT), GoalReport.NOT_ARRIVED, 10, "blocked (test server)")

    def test_3_a_rejected_goal_is_rejected_with_the_servers_reason(self):
        self.d.expect(self, self.d.send(REJECT), GoalReport.REJECTED, 10, "rejects goals at x = 3")

    def test_4_a_goal_cancelled_by_id_is_cancelled(self):
        goal = self.d.send(HOLD)
        time.sleep(0.5)
        self.d.cancel(goal)
        self.d.expect(self, goal, GoalReport.CANCELLED, 5, "cancelled (test server)")

    def test_5_an_empty_cancel_cancels_the_goal_in_progress(self):
        goal = self.d.send(HOLD)
        time.sleep(0.5)
        self.d.cancel("")
        self.d.expect(self, goal, GoalReport.CANCELLED, 5)

    def test_6_a_new_goal_replaces_the_one_in_progress(self):
        first = self.d.send(HOLD)
        time.sleep(0.5)
        second = self.d.send(SUCCEED)
        self.d.expect(self, first, GoalReport.REPLACED, 2, second)
        self.d.expect(self, second, GoalReport.ARRIVED, 10)

    def test_7_a_goal_the_server_preempts_on_its_own_did_not_arrive(self):
        self.d.expect(self, self.d.send(SELF_PREEMPT), GoalReport.NOT_ARRIVED, 10, "preempted by the test server")

    def test_8_a_goal_that_takes_too_long_times_out(self):
        r = self.d.expect(self, self.d.send(HOLD), GoalReport.TIMED_OUT, 12, "not over within 5 s")
        self.assertGreater(r.elapsed, 4.9)

    def test_9_a_goal_in_another_frame_is_refused_before_it_is_sent(self):
        self.d.publish(SUCCEED, frame="base_link")
        self.d.expect(self, "", GoalReport.REJECTED, 5, "base_link")

    def test_a_the_server_dying_mid_goal_is_reported_promptly(self):
        goal = self.d.send(DIE)
        r = self.d.expect(self, goal, GoalReport.SERVER_VANISHED, 5)
        self.assertLess(r.elapsed, 3.0, r.reason)

    def test_b_goals_reach_the_restarted_server(self):
        self.d.expect(self, self.d.send(SUCCEED), GoalReport.ARRIVED, 30)


if __name__ == "__main__":
    rospy.init_node("check_goal_dispatch_actionlib")
    rostest.rosrun("objsearch", "check_goal_dispatch_actionlib", CheckGoalDispatchActionlib)
