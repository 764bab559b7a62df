#!/usr/bin/python3
"""rostest checker: the mapper's grid in the simulated kitchen.

Drives the simulated base through a few goals with actionlib, then compares the mapper's projection
(projected_map: -1 where the sensors saw nothing) with the static map (map): on the cells the sensors saw, its
occupied cells must lie within one cell of a static occupied cell, and the static map's occupied surface cells
(next to a free cell) within one cell of one of its (>= 95 % each). Then faces the
entrance door, closes it with rgbd_sim's set_door and measures how long the revised grid (revised_map) takes to
show it closed, and open again after set_door opens it. Last, save_octomap writes .bt and .ot files and refuses
unusable paths.
"""
import math
import os
import tempfile
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from objsearch_msgs.srv import SaveOctomap, SetDoor

# Viewpoints of the drive (x, y, yaw): the kitchen's entrance, both tables from several sides, back to the door.
DRIVE = [
    (1.05, 1.2, math.pi / 2),
    (2.0, 1.6, math.pi / 2),
    (3.5, 1.8, 0.0),
    (5.5, 1.8, math.pi),
    (5.5, 1.8, math.pi / 2),
    (2.0, 3.4, -math.pi / 2),
    (2.0, 3.4, math.pi),
    (1.05, 1.2, -math.pi / 2),
]
DOOR = (0.6, -0.1, 1.5, 0.1)  # entrance_door's rectangle in the kitchen's layout
FACING_DOOR = (1.05, 1.1, -math.pi / 2)


def goal_at(x, y, yaw):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x = x
    g.target_pose.pose.position.y = y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2)
    return g


class Latest:
    """The newest message of a topic, and when it came."""

    def __init__(self, topic):
        self.msg, self.at = None, 0.0
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, OccupancyGrid, self.take, queue_size=1)

    def take(self, msg):
        with self.lock:
            self.msg, self.at = msg, time.time()

    def get(self, after=0.0, timeout=30.0):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if self.msg is not None and self.at > after:
                    return self.msg
            time.sleep(0.05)
        raise AssertionError("no grid after %.1f s" % timeout)


def cells(grid):
    w, h = grid.info.width, grid.info.height
    return w, h, grid.data


def agreement(mine, theirs, seen, w, h):
    """Fraction of the cells in `mine` (seen ones) with a cell of `theirs` within one cell."""
    hits = total = 0
    for (i, j) in mine:
        if not seen(i, j):
            continue
        total += 1
        if any((i + di, j + dj) in theirs for di in (-1, 0, 1) for dj in (-1, 0, 1)):
            hits += 1
    return hits, total


def match_static_map(test, projected, static, name):
    """How the mapper's projection (-1 where the sensors saw nothing) matches the static map on the cells the
    sensors saw (a cell within one of a known one): the fraction of its occupied cells within one cell of a static
    occupied cell (precision) and of the static map's occupied surface cells (next to a free cell) within one cell
    of one of its (recall); printed, with samples of the stray occupied and the missed surface cells."""
    w, h, p = cells(projected)
    sw, sh, s = cells(static)
    test.assertEqual((w, h), (sw, sh), "the grid keeps the static map's geometry")
    occupied = {(k % w, k // w) for k, v in enumerate(p) if v == 100}
    walls = {(k % w, k // w) for k, v in enumerate(s) if v >= 65}
    known = {(k % w, k // w) for k, v in enumerate(p) if v != -1}

    def seen(i, j):
        return any((i + di, j + dj) in known for di in (-1, 0, 1) for dj in (-1, 0, 1))

    # The static occupied cells a sensor can see: those next to a free one (a thick wall's inside is never seen).
    surface = {(i, j) for (i, j) in walls
               if any(0 <= i + di < w and 0 <= j + dj < h and s[(j + dj) * w + i + di] == 0
                      for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)))}
    hits, total = agreement(occupied, walls, seen, w, h)
    back, seen_walls = agreement(surface, occupied, seen, w, h)
    back_all, seen_all = agreement(walls, occupied, seen, w, h)
    precision = hits / float(max(total, 1))
    recall = back / float(max(seen_walls, 1))
    print("%s: %d cells seen, %d occupied: %.1f %% within one cell of the static map's walls and furniture; "
          "%d static occupied surface cells seen: %.1f %% within one cell of an occupied cell (%.1f %% of all %d "
          "static occupied cells seen, a thick wall's inside too)"
          % (name, len(known), total, 100 * precision, seen_walls, 100 * recall, 100.0 * back_all / max(seen_all, 1),
             seen_all))
    r, ox, oy = projected.info.resolution, projected.info.origin.position.x, projected.info.origin.position.y
    stray = sorted((round(ox + (i + 0.5) * r, 3), round(oy + (j + 0.5) * r, 3)) for (i, j) in occupied
                   if not any((i + di, j + dj) in walls for di in (-2, -1, 0, 1, 2) for dj in (-2, -1, 0, 1, 2)))
    print("%s: %d occupied cells more than two cells from the static map's, e.g. %s"
          % (name, len(stray), stray[::max(1, len(stray) // 25)]))
    missed = sorted((round(ox + (i + 0.5) * r, 3), round(oy + (j + 0.5) * r, 3)) for (i, j) in surface
                    if seen(i, j) and not any((i + di, j + dj) in occupied for di in (-1, 0, 1) for dj in (-1, 0, 1)))
    print("%s: %d static occupied surface cells seen and missed, e.g. %s" % (name, len(missed), missed[::max(1, len(missed) // 25)]))
    return {"seen": len(known), "occupied": total, "precision": precision, "seen_static": seen_walls,
            "recall": recall}


def door_columns(grid):
    """The cells of the door's opening, column by column across it (x), leaving out the columns at its jambs."""
    r, ox, oy = grid.info.resolution, grid.info.origin.position.x, grid.info.origin.position.y
    columns = []
    for i in range(grid.info.width):
        x = ox + (i + 0.5) * r
        if DOOR[0] + r < x < DOOR[2] - r:
            columns.append([j * grid.info.width + i for j in range(grid.info.height)
                            if DOOR[1] <= oy + (j + 0.5) * r <= DOOR[3]])
    return columns


def blocked_fraction(grid, columns):
    """The fraction of the door's columns with an occupied cell: 1 when nothing passes the opening."""
    return sum(1 for c in columns if any(grid.data[k] >= 65 for k in c)) / float(len(columns))


class CheckMapper(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(60)):
            raise AssertionError("no move_base action server after 60 s")
        cls.static = rospy.wait_for_message("map", OccupancyGrid, timeout=60.0)
        cls.projected = Latest("projected_map")
        cls.revised = Latest("revised_map")
        cls.revised.get(timeout=60.0)

    def drive(self, x, y, yaw):
        self.client.send_goal(goal_at(x, y, yaw))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)), "no result within 120 s")
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())

    def test_1_the_grid_matches_the_static_map_where_the_sensors_saw(self):
        for x, y, yaw in DRIVE:
            self.drive(x, y, yaw)
            time.sleep(2.0)  # a few integrations at the viewpoint
        projected = self.projected.get(after=time.time() - 0.5, timeout=10.0)
        m = match_static_map(self, projected, self.static, "mapper")
        self.assertGreater(m["occupied"], 300, "the drive saw few occupied cells")
        self.assertGreaterEqual(m["precision"], 0.95)
        self.assertGreaterEqual(m["recall"], 0.95)

    def test_2_a_closed_door_shows_closed_within_seconds(self):
        self.drive(*FACING_DOOR)
        time.sleep(2.0)
        grid = self.revised.get(after=time.time() - 0.5, timeout=10.0)
        columns = door_columns(grid)
        self.assertGreater(len(columns), 10)
        self.assertLess(blocked_fraction(grid, columns), 0.1, "the door starts open")
        rospy.wait_for_service("set_door", timeout=10.0)
        set_door = rospy.ServiceProxy("set_door", SetDoor)
        # Closed: at least 90 % of the opening's columns blocked; open again: at most 10 %.
        for open_, limit in ((False, 5.0), (True, 10.0)):
            self.assertTrue(set_door("entrance_door", open_).success)
            start = time.time()
            while True:
                grid = self.revised.get(after=time.time() - 0.01, timeout=10.0)
                fraction = blocked_fraction(grid, columns)
                if (fraction <= 0.1) if open_ else (fraction >= 0.9):
                    break
                self.assertLess(time.time() - start, limit, "door not yet %s in the grid after %.1f s (%.0f %% blocked)"
                                % ("open" if open_ else "closed", limit, 100 * fraction))
            print("mapper: the door %s shows %s in the revised grid after %.2f s (%.0f %% of its opening blocked)"
                  % ("opened" if open_ else "closed", "open" if open_ else "closed", time.time() - start,
                     100 * fraction))

    def test_3_save_octomap_writes_files_and_refuses_unusable_paths(self):
        rospy.wait_for_service("save_octomap", timeout=10.0)
        save = rospy.ServiceProxy("save_octomap", SaveOctomap)
        folder = tempfile.mkdtemp()
        for name, first_line in (("kitchen.bt", b"# Octomap OcTree binary file"), ("kitchen.ot", b"# Octomap OcTree file")):
            path = os.path.join(folder, name)
            r = save(path)
            self.assertTrue(r.success, r.message)
            self.assertEqual(r.path, path)
            with open(path, "rb") as f:
                self.assertTrue(f.readline().startswith(first_line))
            self.assertGreater(os.path.getsize(path), 1000)
        for path, expected in (("/nonexistent-dir/x.bt", "cannot write /nonexistent-dir/x.bt"),
                               (os.path.join(folder, "x.pgm"), ".bt")):
            r = save(path)
            self.assertFalse(r.success)
            self.assertIn(expected, r.message)
        self.assertEqual(sorted(os.listdir(folder)), ["kitchen.bt", "kitchen.ot"], "no temporary file is left")


if __name__ == "__main__":
    rospy.init_node("check_mapper")
    rostest.rosrun("objsearch", "mapper_kitchen", CheckMapper)
