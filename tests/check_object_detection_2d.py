#!/usr/bin/python3
"""rostest checker: object_detection_2d on rgbd_sim's frames finds the cereal box on Table 1 within 5 cm of its
true centre in `map` (the world file's table rectangle and height and the box's size, computed here), lists both
models in `searched`, and publishes a bgr8 debug image of the frame's size.

Also the fault suite's good image (`frame`): a mono8 frame with nothing to find, which the node must answer with
an empty detection list."""
import math
import os
import threading
import unittest

import rospy
import rostest
import yaml
from objsearch_msgs.msg import DetectionArray
from sensor_msgs.msg import Image


def frame():
    """A 160x120 mono8 gradient: a good frame without objects (tests/faults/nodes.yaml)."""
    msg = Image()
    msg.header.frame_id = "camera_rgb_optical_frame"
    msg.header.stamp = rospy.Time.now()
    msg.width, msg.height, msg.step, msg.encoding = 160, 120, 160, "mono8"
    msg.data = bytes((x + 2 * y) % 256 for y in range(120) for x in range(160))
    return msg


def cereal_centre(world_path):
    """The cereal box's centre in `map`: the centre of its furniture's rectangle (plus its offset), half its
    height above the furniture's top."""
    world = yaml.safe_load(open(world_path))
    layout = yaml.safe_load(open(os.path.join(os.path.dirname(world_path), world["layout"])))
    cereal = next(o for o in world["objects"] if o["name"] == "cereal")
    rect = next(f["rect"] for f in layout["furniture"] if f["name"] == cereal["furniture"])
    height = next(f["height"] for f in world["furniture"] if f["name"] == cereal["furniture"])
    dx, dy = cereal.get("offset", [0.0, 0.0])
    return ((rect[0] + rect[2]) / 2 + dx, (rect[1] + rect[3]) / 2 + dy, height + cereal["shape"]["size"][2] / 2)


class ObjectDetection2d(unittest.TestCase):
    def test_cereal_within_5_cm_in_map(self):
        rospy.init_node("check_object_detection_2d")
        truth = cereal_centre(rospy.get_param("~world"))
        found, debug = [], []
        done = threading.Event()

        def on_detections(m):
            if any(d.instance_id == "cereal" and d.has_pose_map for d in m.detections):
                found.append(m)
                if debug:
                    done.set()

        def on_debug(m):
            debug.append(m)
            if found:
                done.set()

        rospy.Subscriber("detections", DetectionArray, on_detections)
        rospy.Subscriber("debug_image", Image, on_debug)
        self.assertTrue(done.wait(180.0), "no cereal detection with a map pose (and debug image) in 180 s")
        m = found[0]
        self.assertEqual(sorted(m.searched), ["cereal", "coke"])
        self.assertTrue(m.has_sensor_pose_map)
        d = next(d for d in m.detections if d.instance_id == "cereal")
        p = d.pose_map.position
        error = math.dist((p.x, p.y, p.z), truth)
        rospy.loginfo("cereal at (%.3f, %.3f, %.3f), truth (%.3f, %.3f, %.3f): %.1f cm, confidence %.2f, range %.2f m",
                      p.x, p.y, p.z, *truth, 100 * error, d.confidence, d.range)
        self.assertLess(error, 0.05)
        self.assertEqual(d.object_class, "cereal_box")
        self.assertGreater(d.roi.width, 10)
        self.assertTrue(0.0 < d.confidence <= 1.0)
        image = debug[-1]
        self.assertEqual((image.encoding, image.width, image.height), ("bgr8", 640, 480))


if __name__ == "__main__":
    rostest.rosrun("objsearch", "object_detection_2d_on_rendered_frames", ObjectDetection2d)
