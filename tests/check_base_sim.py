#!/usr/bin/python3
"""rostest checker: base_sim behaves as move_base + a robot for a real actionlib client.

Drives the simulated base through Python's actionlib.SimpleActionClient (the client move_base users write) on
the kitchen map: a goal behind Table 1 is reached (SUCCEEDED, /odom and /tf at the goal, the plan on
move_base/plan avoids the table), a goal inside the table is ABORTED with a reason, a goal in another frame is
REJECTED, a cancelled goal is PREEMPTED and the base stops, and a new goal preempts the one in progress.

Private parameters: start_x, start_y (the base's start pose).
"""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from tf2_msgs.msg import TFMessage


def goal_at(x, y, yaw, frame="map"):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x = x
    g.target_pose.pose.position.y = y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2)
    return g


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class CheckBaseSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(30)):
            raise AssertionError("no move_base action server after 30 s")
        rospy.wait_for_message("map", OccupancyGrid, timeout=30.0)

    def wait_odom(self):
        return rospy.wait_for_message("odom", Odometry, timeout=10.0)

    def test_1_reaches_a_goal_behind_table_1(self):
        plans = []
        sub = rospy.Subscriber("move_base/plan", Path, plans.append)
        grid = rospy.wait_for_message("map", OccupancyGrid, timeout=10.0)
        self.client.send_goal(goal_at(2.0, 3.4, -math.pi / 2))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)), "no result within 60 s")
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        odom = self.wait_odom()
        p = odom.pose.pose
        self.assertEqual(odom.header.frame_id, "odom")
        self.assertEqual(odom.child_frame_id, "base_link")
        self.assertLess(math.hypot(p.position.x - 2.0, p.position.y - 3.4), 0.06)
        self.assertLess(abs(math.remainder(yaw_of(p.orientation) + math.pi / 2, 2 * math.pi)), 0.06)
        self.assertLess(abs(odom.twist.twist.linear.x), 1e-9, "stands still at the goal")
        tf = rospy.wait_for_message("/tf", TFMessage, timeout=10.0)
        frames = {(t.header.frame_id, t.child_frame_id): t for t in tf.transforms}
        self.assertIn(("map", "odom"), frames)
        base = frames[("odom", "base_link")].transform.translation
        self.assertLess(math.hypot(base.x - 2.0, base.y - 3.4), 0.06)
        sub.unregister()
        self.assertTrue(plans, "a plan was published on move_base/plan")
        info = grid.info
        for pose in plans[0].poses:
            col = int((pose.pose.position.x - info.origin.position.x) / info.resolution)
            row = int((pose.pose.position.y - info.origin.position.y) / info.resolution)
            self.assertEqual(grid.data[row * info.width + col], 0, "plan point %s on a free cell" % pose.pose.position)
        # Round the table, not through it: longer than the straight 3.05 m from the entrance.
        length = sum(math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
                     for a, b in zip(plans[0].poses, plans[0].poses[1:]))
        self.assertGreater(length, 3.15)

    def test_2_a_goal_inside_a_table_is_aborted_with_a_reason(self):
        self.client.send_goal(goal_at(4.5, 1.8, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn("obstacle", self.client.get_goal_status_text())

    def test_3_a_goal_in_another_frame_is_rejected(self):
        self.client.send_goal(goal_at(1.0, 1.0, 0.0, frame="base_link"))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.REJECTED)
        self.assertIn("base_link", self.client.get_goal_status_text())

    def test_4_cancel_preempts_and_the_base_stops(self):
        self.client.send_goal(goal_at(5.5, 1.0, 0.0))
        time.sleep(1.0)
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        first = self.wait_odom().pose.pose.position
        time.sleep(0.5)
        second = self.wait_odom().pose.pose.position
        self.assertLess(math.hypot(second.x - first.x, second.y - first.y), 1e-6, "the base stopped")

    def test_5_a_new_goal_preempts_the_one_in_progress(self):
        first = actionlib.ActionClient("move_base", MoveBaseAction)
        self.assertTrue(first.wait_for_server(rospy.Duration(10)))
        handle = first.send_goal(goal_at(5.5, 1.0, 0.0))
        time.sleep(1.0)
        self.client.send_goal(goal_at(1.05, 0.5, math.pi / 2))
        deadline = time.time() + 10
        while handle.get_goal_status() != GoalStatus.PREEMPTED and time.time() < deadline:
            time.sleep(0.1)
        self.assertEqual(handle.get_goal_status(), GoalStatus.PREEMPTED)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())


if __name__ == "__main__":
    rospy.init_node("check_base_sim")
    rostest.rosrun("objsearch", "check_base_sim", CheckBaseSim)
