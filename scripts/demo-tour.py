#!/usr/bin/python3
"""Drives a move_base action server (base_sim, or a real robot's move_base) round the waypoints of a map
layout, printing each goal's outcome, time and the pose /odom reports. Usage: demo-tour.py LAYOUT.yaml"""
import math
import sys
import time

import actionlib
import rospy
import yaml
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry

STATES = {v: k for k, v in vars(GoalStatus).items() if k.isupper() and isinstance(v, int)}


def main(layout_path):
    with open(layout_path) as f:
        waypoints = yaml.safe_load(f)["waypoints"]
    rospy.init_node("demo_tour", anonymous=True)
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(30)):
        sys.exit("demo-tour: no move_base action server after 30 s")
    tour = waypoints[1:] + waypoints[:1]  # from the entrance round every waypoint and back
    failed = 0
    for wp in tour:
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = wp["at"]
        yaw = wp.get("yaw", 0.0)
        goal.target_pose.pose.orientation.z = math.sin(yaw / 2)
        goal.target_pose.pose.orientation.w = math.cos(yaw / 2)
        start = time.time()
        client.send_goal(goal)
        client.wait_for_result(rospy.Duration(120))
        state = client.get_state()
        p = rospy.wait_for_message("odom", Odometry, timeout=10).pose.pose.position
        print("  %-14s %-9s in %4.1f s, odom (%.2f, %.2f)" % (wp["name"], STATES.get(state, state),
                                                          time.time() - start, p.x, p.y), flush=True)
        failed += state != GoalStatus.SUCCEEDED
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main(sys.argv[1])
