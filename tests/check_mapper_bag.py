#!/usr/bin/python3
"""rostest checker: the mapper's grid from a recorded drive through the kitchen (tests/mapper_bag.test).

Waits until the played bag (~bag) reaches its end on simulated time, then compares the mapper's last projection
(projected_map: -1 where the sensors saw nothing) with map_server's static kitchen map: on the cells the sensors
saw, >= 95 % of its occupied cells lie within one cell of a static occupied cell (walls and furniture), and >=
95 % of the static occupied cells it saw within one cell of one of its occupied cells.

Private parameter: bag (the played bag's path).
"""
import time
import unittest

import rosbag
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

from check_mapper import Latest, match_static_map


class CheckMapperBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            cls.bag_start, cls.bag_end = bag.get_start_time(), bag.get_end_time()
            cls.bag_counts = {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}
        cls.static = rospy.wait_for_message("map", OccupancyGrid, timeout=30.0)
        cls.projected = Latest("projected_map")
        deadline = time.time() + 60.0
        while rospy.get_time() < cls.bag_end - 0.05:
            if time.time() > deadline or rospy.is_shutdown():
                raise AssertionError("the bag did not play to its end (simulated time %.1f, bag %.1f-%.1f)"
                                     % (rospy.get_time(), cls.bag_start, cls.bag_end))
            time.sleep(0.1)
        time.sleep(1.0)  # the mapper's last integration of the bag's last data
        cls.last = cls.projected.get(timeout=10.0)

    def test_the_grid_matches_the_static_maps_walls_and_furniture_where_the_sensors_saw(self):
        print("mapper_bag: played %.1f s of %s" % (self.bag_end - self.bag_start, self.bag_counts))
        self.assertGreater(self.bag_counts.get("/camera/depth_registered/points", 0), 10, "the bag holds few clouds")
        self.assertGreater(self.bag_counts.get("/scan", 0), 50, "the bag holds few scans")
        m = match_static_map(self, self.last, self.static, "mapper_bag")
        self.assertGreater(m["occupied"], 300, "the drive saw few occupied cells")
        self.assertGreaterEqual(m["precision"], 0.95)
        self.assertGreaterEqual(m["recall"], 0.95)


if __name__ == "__main__":
    rospy.init_node("check_mapper_bag")
    rostest.rosrun("objsearch", "check_mapper_bag", CheckMapperBag)
