#!/usr/bin/python3
"""The drive of tests/data/kitchen_drive.bag (tests/data/kitchen_drive.launch): sends base_sim the viewpoints of
the mapper's rostest (tests/check_mapper.py's DRIVE) through actionlib, pausing 1 s at each, and meanwhile
republishes rgbd_sim's clouds (camera/depth_registered/points_all) on camera/depth_registered/points thinned to
one a second and to the x, y, z fields (organised, NaN where no return), so that the bag stays small."""
import math
import os
import sys
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from sensor_msgs.msg import PointCloud2, PointField

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), ".."))
from check_mapper import DRIVE  # noqa: E402  (the mapper rostest's viewpoints: one list for both)

PERIOD = 1.0  # s between kept clouds


class Thinner:
    def __init__(self):
        self.last = None
        self.lock = threading.Lock()
        self.out = rospy.Publisher("camera/depth_registered/points", PointCloud2, queue_size=2)
        self.sub = rospy.Subscriber("camera/depth_registered/points_all", PointCloud2, self.take, queue_size=2,
                                    buff_size=1 << 22)

    def take(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            if self.last is not None and t - self.last < PERIOD:
                return
            self.last = t
        offsets = [next(f.offset for f in msg.fields if f.name == c) for c in "xyz"]
        data, step = bytes(msg.data), msg.point_step
        xyz = b"".join(data[k + o:k + o + 4] for k in range(0, len(data), step) for o in offsets)
        out = PointCloud2()
        out.header = msg.header
        out.height, out.width = msg.height, msg.width
        out.fields = [PointField(c, 4 * i, PointField.FLOAT32, 1) for i, c in enumerate("xyz")]
        out.point_step, out.is_dense = 12, False
        out.row_step = 12 * msg.width
        out.is_bigendian = msg.is_bigendian
        out.data = xyz
        self.out.publish(out)


def goal_at(x, y, yaw):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x = x
    g.target_pose.pose.position.y = y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2)
    return g


def main():
    rospy.init_node("kitchen_drive")
    thinner = Thinner()
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60)):
        sys.exit("kitchen_drive: no move_base action server after 60 s")
    rospy.sleep(2.0)  # rosbag record subscribes and the first clouds and scans come in
    for x, y, yaw in DRIVE:
        client.send_goal(goal_at(x, y, yaw))
        if not client.wait_for_result(rospy.Duration(60)) or client.get_state() != GoalStatus.SUCCEEDED:
            sys.exit("kitchen_drive: viewpoint (%.2f, %.2f) not reached: %s" % (x, y, client.get_goal_status_text()))
        rospy.sleep(1.0)
    rospy.loginfo("kitchen_drive: drove through %d viewpoints; %s", len(DRIVE), thinner.last)


if __name__ == "__main__":
    main()
