#!/usr/bin/python3
"""rostest checker: /map (latched), /map_metadata and the static_map service hold the expected map.

Private parameters: width, height, resolution, origin_x, origin_y, frame_id, occupied_cells and free_cells
(lists of [column, row], row 0 at the bottom).
Also checks that the running map_server is the binary installed in $OBJSEARCH_WS/lib/objsearch, the only one
roslib finds, even when cargo's copy exists under target/.
"""
import os
import subprocess
import unittest
import xmlrpc.client

import roslib.packages
import rosgraph
import rospy
import rostest
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap


class CheckMap(unittest.TestCase):
    def setUp(self):
        self.p = {k: rospy.get_param("~" + k) for k in
                  ("width", "height", "resolution", "origin_x", "origin_y", "frame_id",
                   "occupied_cells", "free_cells")}

    def check_grid(self, grid, where):
        p = self.p
        self.assertEqual(grid.header.frame_id, p["frame_id"], where)
        self.check_info(grid.info, where)
        self.assertEqual(len(grid.data), p["width"] * p["height"], where)
        for col, row in p["occupied_cells"]:
            self.assertEqual(grid.data[row * grid.info.width + col], 100, "%s: cell (%d, %d) occupied" % (where, col, row))
        for col, row in p["free_cells"]:
            self.assertEqual(grid.data[row * grid.info.width + col], 0, "%s: cell (%d, %d) free" % (where, col, row))

    def check_info(self, info, where):
        p = self.p
        self.assertEqual((info.width, info.height), (p["width"], p["height"]), where)
        self.assertAlmostEqual(info.resolution, p["resolution"], places=6, msg=where)
        self.assertAlmostEqual(info.origin.position.x, p["origin_x"], places=6, msg=where)
        self.assertAlmostEqual(info.origin.position.y, p["origin_y"], places=6, msg=where)
        self.assertAlmostEqual(info.origin.orientation.w, 1.0, places=6, msg=where)

    def test_map_topic(self):
        self.check_grid(rospy.wait_for_message("map", OccupancyGrid, timeout=30.0), "/map")

    def test_map_metadata_topic(self):
        self.check_info(rospy.wait_for_message("map_metadata", MapMetaData, timeout=30.0), "/map_metadata")

    def test_static_map_service(self):
        rospy.wait_for_service("static_map", timeout=30.0)
        self.check_grid(rospy.ServiceProxy("static_map", GetMap)().map, "static_map")

    def test_rostopic_echo_prints_the_map(self):
        rospy.wait_for_message("map", OccupancyGrid, timeout=30.0)
        out = subprocess.run(["rostopic", "echo", "-n1", "/map"], capture_output=True, text=True, timeout=30)
        self.assertEqual(out.returncode, 0, out.stderr)
        for line in ('frame_id: "%s"' % self.p["frame_id"], "width: %d" % self.p["width"],
                     "height: %d" % self.p["height"]):
            self.assertIn(line, out.stdout)

    def test_running_binary_is_the_installed_one(self):
        installed = os.path.join(os.environ["OBJSEARCH_WS"], "lib", "objsearch", "map_server")
        self.assertEqual(roslib.packages.find_node("objsearch", "map_server"), [installed])
        api = rosgraph.Master("/check_map").lookupNode("/map_server")
        code, _, pid = xmlrpc.client.ServerProxy(api).getPid("/check_map")
        self.assertEqual(code, 1)
        self.assertEqual(os.path.realpath("/proc/%d/exe" % pid), installed)


if __name__ == "__main__":
    rospy.init_node("check_map")
    rostest.rosrun("objsearch", "check_map", CheckMap)
