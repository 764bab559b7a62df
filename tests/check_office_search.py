#!/usr/bin/python3
"""rostest checker: vs_planner finds the target on the office floor while a door closes mid-run.

The search result must name the target found within 1.5 m of where it is, with a belief above 0.8; the door
must have closed (a new map with the door's opening occupied) before the target was found; after that the
robot never stands in the closed doorway, and it passes the room's other door and is in the room. The
heat map, the plan, the goal and the team packets must have been published.

Private parameters: x, y (the target), closed_door, other_door, room ([x0, y0, x1, y1] in the map frame).
"""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from objsearch_msgs.msg import SearchResult, TeamBelief


def inside(rect, x, y, grow=0.0):
    return rect[0] - grow <= x <= rect[2] + grow and rect[1] - grow <= y <= rect[3] + grow


class CheckOfficeSearch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.target = (rospy.get_param("~x"), rospy.get_param("~y"))
        cls.closed_door = rospy.get_param("~closed_door")
        cls.other_door = rospy.get_param("~other_door")
        cls.room = rospy.get_param("~room")
        cls.lock = threading.Lock()
        cls.poses = []
        cls.closed_at = None
        cls.packets = []
        cls.goals = []
        rospy.Subscriber("map", OccupancyGrid, cls.on_map)
        rospy.Subscriber("base_pose_ground_truth", Odometry, cls.on_pose)
        rospy.Subscriber("team_belief", TeamBelief, cls.packets.append)
        rospy.Subscriber("current_goal", PoseStamped, cls.goals.append)
        cls.result = rospy.wait_for_message("search_result", SearchResult, timeout=280.0)
        cls.result_at = rospy.get_time()
        cls.heat = rospy.wait_for_message("belief_map/coke", OccupancyGrid, timeout=10.0)
        cls.plan = rospy.wait_for_message("plan", Path, timeout=10.0)

    @classmethod
    def on_map(cls, msg):
        info = msg.info
        x0, y0, x1, y1 = cls.closed_door
        cx = int(((x0 + x1) / 2 - info.origin.position.x) / info.resolution)
        cy = int(((y0 + y1) / 2 - info.origin.position.y) / info.resolution)
        if msg.data[cy * info.width + cx] >= 65:
            with cls.lock:
                if cls.closed_at is None:
                    cls.closed_at = rospy.get_time()

    @classmethod
    def on_pose(cls, msg):
        p = msg.pose.pose.position
        with cls.lock:
            cls.poses.append((rospy.get_time(), p.x, p.y))

    def test_the_target_is_found_where_it_is(self):
        r = self.result
        self.assertEqual(r.reason, "found", r)
        self.assertEqual(list(r.targets), ["coke"])
        self.assertTrue(r.found[0], r)
        p = r.positions[0]
        self.assertLess(math.hypot(p.x - self.target[0], p.y - self.target[1]), 1.5, r)
        self.assertGreater(r.confidence[0], 0.8)
        self.assertGreater(r.analyses, 0)
        self.assertGreater(r.distance, 5.0, "the robot had to drive to the room")

    def test_the_door_closed_mid_run_and_the_robot_went_round_through_the_other_door(self):
        with self.lock:
            closed_at, poses = self.closed_at, list(self.poses)
        self.assertIsNotNone(closed_at, "the door never closed")
        self.assertLess(closed_at, self.result_at, "the door closed after the search ended")
        after = [(x, y) for t, x, y in poses if t > closed_at + 0.5]
        self.assertFalse(any(inside(self.closed_door, x, y, 0.1) for x, y in after),
                         "the robot crossed the closed door")
        self.assertTrue(any(inside(self.other_door, x, y, 0.3) for x, y in after),
                        "the robot did not pass the other door")
        self.assertTrue(any(inside(self.room, x, y) for x, y in after), "the robot never entered the room")

    def test_heat_map_plan_goal_and_packets_were_published(self):
        self.assertEqual((self.heat.info.width, self.heat.info.height), (48, 15))
        self.assertEqual(max(self.heat.data), 100)
        self.assertGreaterEqual(len(self.plan.poses), 2)
        self.assertTrue(self.goals, "no current_goal")
        self.assertTrue(self.packets, "no team_belief")
        p = self.packets[-1]
        self.assertEqual(p.robot_id, "robot1")
        self.assertEqual(len(p.beliefs), 48 * 15)
        self.assertAlmostEqual(sum(p.beliefs), 1.0, places=3)


if __name__ == "__main__":
    rospy.init_node("check_office_search")
    rostest.rosrun("objsearch", "check_office_search", CheckOfficeSearch)
