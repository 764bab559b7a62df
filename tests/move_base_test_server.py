#!/usr/bin/python3
"""A move_base action server for tests: Debian's actionlib.SimpleActionServer serving
move_base_msgs/MoveBaseAction on `move_base` (as move_base itself does), which handles each goal as the goal's x
coordinate says:

  x = 1  succeeds after 0.5 s (feedback at 10 Hz meanwhile)
  x = 2  aborts after 0.5 s
  x = 3  rejects it (at the ActionServer layer, before the simple server sees it: SimpleActionServer accepts
         every goal it takes)
  x = 4  holds it (active, feedback at 10 Hz) until it is cancelled or replaced
  x = 5  the server process dies 0.5 s into the goal (os._exit: no result, no more status)
  x = 6  preempts it on its own after 0.5 s (as when another client cancels it)
Any other x aborts at once, saying so.
"""
import os

import actionlib
import rospy
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback


class TestServer(actionlib.SimpleActionServer):
    def internal_goal_callback(self, goal):
        if round(goal.get_goal().target_pose.pose.position.x) == 3:
            goal.set_rejected(None, "the test server rejects goals at x = 3")
            return
        super().internal_goal_callback(goal)


def execute(goal):
    mode = round(goal.target_pose.pose.position.x)
    start = rospy.get_time()
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        if server.is_preempt_requested():
            server.set_preempted(None, "cancelled (test server)")
            return
        t = rospy.get_time() - start
        if mode == 1 and t >= 0.5:
            server.set_succeeded(None, "reached the goal (test server)")
            return
        if mode == 2 and t >= 0.5:
            server.set_aborted(None, "blocked (test server)")
            return
        if mode == 5 and t >= 0.5:
            rospy.logwarn("move_base_test_server: dying on command")
            os._exit(1)
        if mode == 6 and t >= 0.5:
            server.set_preempted(None, "preempted by the test server itself")
            return
        if mode not in (1, 2, 4, 5, 6):
            server.set_aborted(None, "the test server has no behaviour for x = %s" % mode)
            return
        feedback = MoveBaseFeedback()
        feedback.base_position.header.frame_id = "map"
        feedback.base_position.pose.orientation.w = 1.0
        server.publish_feedback(feedback)
        rate.sleep()


if __name__ == "__main__":
    rospy.init_node("move_base")
    server = TestServer("move_base", MoveBaseAction, execute_cb=execute, auto_start=False)
    server.start()
    rospy.loginfo("move_base_test_server: up")
    rospy.spin()
