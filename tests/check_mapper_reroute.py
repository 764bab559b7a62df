#!/usr/bin/python3
"""rostest checker: the planners on the mapper's grid reroute round a door that closed (tests/mapper_reroute.test).

map_server's map is the world (rgbd_sim renders it); base_sim and vs_planner see only the mapper's revised_map.
When the robot comes within ~close_within m of the door (in its laser's view), the checker closes the door in the
world (map_server's set_door). The revised grid must show the door open at first and closed (>= 90 % of the
opening's columns blocked) within 5 s after the world's door closed; from then on no path of base_sim (move_base/plan)
passes the doorway, the robot never stands in it, passes the room's other door and is in the room, and the
search ends with the target found within 1.5 m of where it is.

Private parameters: x, y (the target), closed_door, other_door, room ([x0, y0, x1, y1] in the map frame),
door_name (the closed door's name in map_server's layout), close_within (m).
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from objsearch_msgs.msg import SearchResult
from objsearch_msgs.srv import SetDoor

LATENCY_LIMIT = 5.0  # s from the world's door closing to the mapper's grid showing it closed


def inside(rect, x, y, grow=0.0):
    return rect[0] - grow <= x <= rect[2] + grow and rect[1] - grow <= y <= rect[3] + grow


def door_columns(info, door):
    """The cells of the door's opening, column by column across it (x), leaving out the columns at its jambs."""
    r, ox, oy = info.resolution, info.origin.position.x, info.origin.position.y
    columns = []
    for i in range(info.width):
        x = ox + (i + 0.5) * r
        if door[0] + r < x < door[2] - r:
            columns.append([j * info.width + i for j in range(info.height) if door[1] <= oy + (j + 0.5) * r <= door[3]])
    return columns


def blocked_fraction(msg, door):
    """The fraction of the door's columns with an occupied cell: 1 when nothing passes the opening."""
    columns = door_columns(msg.info, door)
    return sum(1 for c in columns if any(msg.data[k] >= 65 for k in c)) / float(len(columns))


class CheckMapperReroute(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.target = (rospy.get_param("~x"), rospy.get_param("~y"))
        cls.door = rospy.get_param("~closed_door")
        cls.other_door = rospy.get_param("~other_door")
        cls.room = rospy.get_param("~room")
        cls.door_name = rospy.get_param("~door_name")
        cls.close_within = rospy.get_param("~close_within")
        cls.closing = threading.Event()
        cls.closed_from = None  # the robot's distance to the door when the checker closed it
        cls.lock = threading.Lock()
        cls.world_closed_at = None
        cls.revised = []  # (time, blocked fraction)
        cls.paths = []  # (time, [(x, y)])
        cls.poses = []  # (time, x, y)
        rospy.Subscriber("map", OccupancyGrid, cls.on_world)
        rospy.Subscriber("revised_map", OccupancyGrid, cls.on_revised, queue_size=1)
        rospy.Subscriber("move_base/plan", Path, cls.on_path)
        rospy.Subscriber("base_pose_ground_truth", Odometry, cls.on_pose)
        rospy.wait_for_service("set_door", timeout=30.0)
        set_door = rospy.ServiceProxy("set_door", SetDoor)
        if cls.closing.wait(timeout=80.0):
            done = set_door(cls.door_name, False)
            if not done.success:
                raise AssertionError("set_door %s refused: %s" % (cls.door_name, done.message))
        cls.result = rospy.wait_for_message("search_result", SearchResult, timeout=110.0)
        cls.result_at = time.time()

    @classmethod
    def on_world(cls, msg):
        if blocked_fraction(msg, cls.door) >= 0.9:
            with cls.lock:
                if cls.world_closed_at is None:
                    cls.world_closed_at = time.time()

    @classmethod
    def on_revised(cls, msg):
        fraction = blocked_fraction(msg, cls.door)
        with cls.lock:
            cls.revised.append((time.time(), fraction))

    @classmethod
    def on_path(cls, msg):
        points = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
        with cls.lock:
            cls.paths.append((time.time(), points))

    @classmethod
    def on_pose(cls, msg):
        p = msg.pose.pose.position
        d = cls.door
        distance = math.hypot(p.x - (d[0] + d[2]) / 2, p.y - (d[1] + d[3]) / 2)
        with cls.lock:
            cls.poses.append((time.time(), p.x, p.y))
            if distance < cls.close_within and not cls.closing.is_set():
                cls.closed_from = distance
                cls.closing.set()

    def revised_closed_at(self):
        """When the mapper's grid first showed the door closed after the world's closed, and the latency."""
        with self.lock:
            world, revised = self.world_closed_at, list(self.revised)
        self.assertIsNotNone(world, "the door never closed in the world")
        self.assertLess(world, self.result_at, "the door closed after the search ended")
        self.assertTrue(revised and revised[0][1] <= 0.1, "the mapper's first grid does not show the door open: %s"
                        % (revised[:1],))
        closed = [t for t, f in revised if t >= world and f >= 0.9]
        self.assertTrue(closed, "the mapper's grid never showed the door closed (last: %.0f %% blocked)"
                        % (100 * revised[-1][1]))
        return closed[0], closed[0] - world

    def test_1_the_mappers_grid_shows_the_door_closed_within_seconds(self):
        at, latency = self.revised_closed_at()
        print("mapper_reroute: the door closed in the world with the robot %.2f m from it; the mapper's grid shows it "
              "closed %.2f s later" % (self.closed_from, latency))
        self.assertLess(latency, LATENCY_LIMIT)

    def test_2_the_planners_avoid_the_door_and_the_search_finishes_round_it(self):
        at, _ = self.revised_closed_at()
        with self.lock:
            paths, poses = list(self.paths), list(self.poses)
        later = [(t, pts) for t, pts in paths if t > at + 0.5]
        self.assertTrue(later, "base_sim planned no path after the mapper saw the door closed")
        through = [t - at for t, pts in later if any(inside(self.door, x, y, 0.05) for x, y in pts)]
        self.assertFalse(through, "paths through the closed door %s s after the mapper saw it" % through)
        after = [(x, y) for t, x, y in poses if t > at + 0.5]
        self.assertFalse(any(inside(self.door, x, y, 0.1) for x, y in after), "the robot crossed the closed door")
        self.assertTrue(any(inside(self.other_door, x, y, 0.3) for x, y in after), "the robot did not pass the other door")
        self.assertTrue(any(inside(self.room, x, y) for x, y in after), "the robot never entered the room")
        r = self.result
        self.assertEqual(r.reason, "found", r)
        self.assertTrue(r.found[0], r)
        p = r.positions[0]
        self.assertLess(math.hypot(p.x - self.target[0], p.y - self.target[1]), 1.5, r)
        print("mapper_reroute: %d paths after the mapper saw the door closed, none through it; found the target at "
              "(%.1f, %.1f) after %.1f m, %.1f s" % (len(later), p.x, p.y, r.distance, r.time))


if __name__ == "__main__":
    rospy.init_node("check_mapper_reroute")
    rostest.rosrun("objsearch", "check_mapper_reroute", CheckMapperReroute)
