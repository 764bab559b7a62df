#!/usr/bin/python3
"""rostest checker: rgbd_sim's sensor topics as ROS tools see them.

With map_server, base_sim and rgbd_sim running (the robot at Table 1's south viewpoint), checks each topic's
type, size, encoding and frame; that the depth at the image centre is where the centre pixel's ray, built from
/tf_static, camera_info and base_pose_ground_truth, meets the world file's boxes and cylinders (computed here,
independently of the renderer); that move_object changes what the centre pixel sees and that both services
refuse unknown names; and that `rosbag record` writes every sensor topic.

Private parameters: world (the world file rgbd_sim renders).
"""
import math
import os
import struct
import subprocess
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
import yaml
from nav_msgs.msg import Odometry
from objsearch_msgs.srv import MoveObject, SetDoor
from sensor_msgs.msg import CameraInfo, Image, LaserScan, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

OPTICAL = "camera_rgb_optical_frame"
TOPICS = {
    "camera/rgb/image_raw": "sensor_msgs/Image",
    "camera/depth/image_raw": "sensor_msgs/Image",
    "camera/rgb/camera_info": "sensor_msgs/CameraInfo",
    "camera/depth_registered/points": "sensor_msgs/PointCloud2",
    "scan": "sensor_msgs/LaserScan",
}


def rotate(q, v):
    """v rotated by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    # t = 2 q_vec x v; v' = v + w t + q_vec x t
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx))


def compose(a, b):
    """(translation, quaternion) a * b."""
    (ta, qa), (tb, qb) = a, b
    rt = rotate(qa, tb)
    x1, y1, z1, w1 = qa
    x2, y2, z2, w2 = qb
    q = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
         w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
    return (tuple(ta[i] + rt[i] for i in range(3)), q)


def slab_hit(o, d, lo, hi):
    """Entry t of the ray o + t d into the axis-aligned box [lo, hi], or None."""
    t0, t1 = -math.inf, math.inf
    for k in range(3):
        if abs(d[k]) < 1e-12:
            if not lo[k] <= o[k] <= hi[k]:
                return None
            continue
        a, b = (lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    return t0 if t0 <= t1 and t0 > 0 else None


class Geometry:
    """The world file's furniture, obstacles and objects (walls are farther than anything the checks aim at)."""

    def __init__(self, world_path, moved=None):
        world = yaml.safe_load(open(world_path))
        layout = yaml.safe_load(open(os.path.join(os.path.dirname(world_path), world["layout"])))
        rects = {f["name"]: f["rect"] for f in layout["furniture"]}
        heights = {f["name"]: f["height"] for f in world["furniture"]}
        self.solids = [(name, ("box", [r[0], r[1], 0.0], [r[2], r[3], heights[name]], 0.0, (0, 0, 0)))
                       for name, r in rects.items()]
        for o in world["objects"]:
            on, offset, yaw = o["furniture"], o.get("offset", [0, 0]), o.get("yaw", 0.0)
            if moved and o["name"] == moved[0]:
                on, offset, yaw = moved[1], moved[2], moved[3]
            r = rects[on]
            cx, cy = (r[0] + r[2]) / 2 + offset[0], (r[1] + r[3]) / 2 + offset[1]
            shape = o["shape"]
            if shape["type"] == "box":
                sx, sy, sz = shape["size"]
                centre = (cx, cy, heights[on] + sz / 2)
                self.solids.append((o["name"], ("obox", centre, (sx / 2, sy / 2, sz / 2), yaw, None)))
            else:
                c = shape
                centre = (cx, cy, heights[on] + c["height"] / 2)
                self.solids.append((o["name"], ("cyl", centre, (c["radius"], c["height"] / 2), 0.0, None)))

    def first_hit(self, o, d):
        best = (math.inf, "floor")
        if d[2] < 0:
            best = (-o[2] / d[2], "floor")
        for name, (kind, a, b, yaw, _) in self.solids:
            if kind == "box":
                t = slab_hit(o, d, a, b)
            elif kind == "obox":
                c, s = math.cos(-yaw), math.sin(-yaw)
                rel = [o[i] - a[i] for i in range(3)]
                lo = (c * rel[0] - s * rel[1], s * rel[0] + c * rel[1], rel[2])
                ld = (c * d[0] - s * d[1], s * d[0] + c * d[1], d[2])
                t = slab_hit(lo, ld, [-b[0], -b[1], -b[2]], list(b))
            else:
                t = self.cylinder_hit(o, d, a, b)
            if t is not None and t < best[0]:
                best = (t, name)
        return best

    @staticmethod
    def cylinder_hit(o, d, centre, size):
        radius, half = size
        p = [o[i] - centre[i] for i in range(3)]
        a = d[0] ** 2 + d[1] ** 2
        b = p[0] * d[0] + p[1] * d[1]
        c = p[0] ** 2 + p[1] ** 2 - radius ** 2
        hits = []
        if a > 0 and b * b - a * c >= 0:
            t = (-b - math.sqrt(b * b - a * c)) / a
            if t > 0 and abs(p[2] + t * d[2]) <= half:
                hits.append(t)
        if d[2] != 0:
            t = (half * (1 if p[2] > 0 else -1) - p[2]) / d[2]
            if t > 0 and (p[0] + t * d[0]) ** 2 + (p[1] + t * d[1]) ** 2 <= radius ** 2:
                hits.append(t)
        return min(hits) if hits else None


def depth_at(msg, u, v):
    return struct.unpack_from("<f", msg.data, v * msg.step + 4 * u)[0]


class CheckRgbdSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.world = rospy.get_param("~world")
        cls.tf = rospy.wait_for_message("/tf_static", TFMessage, timeout=60.0)
        cls.info = rospy.wait_for_message("camera/rgb/camera_info", CameraInfo, timeout=60.0)

    def wait(self, topic, cls, after=None):
        deadline = time.time() + 60
        while time.time() < deadline:
            msg = rospy.wait_for_message(topic, cls, timeout=60.0)
            if after is None or msg.header.stamp > after:
                return msg
        self.fail("no %s after %s" % (topic, after))

    def centre_ray(self):
        """Origin and direction (map) of the centre pixel's ray, scaled so that t is the optical depth."""
        tfs = {(t.header.frame_id, t.child_frame_id): t.transform for t in self.tf.transforms}
        chain = [tfs[("base_link", "camera_link")], tfs[("camera_link", OPTICAL)]]
        odom = rospy.wait_for_message("base_pose_ground_truth", Odometry, timeout=30.0)
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        pose = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        for t in chain:
            pose = compose(pose, ((t.translation.x, t.translation.y, t.translation.z),
                                  (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w)))
        k = self.info.K
        ray = ((320 - k[2]) / k[0], (240 - k[5]) / k[4], 1.0)
        return pose[0], rotate(pose[1], ray)

    def centre_depth(self, after=None):
        msg = self.wait("camera/depth/image_raw", Image, after)
        values = sorted(z for v in range(238, 243) for u in range(318, 323)
                        if not math.isnan(z := depth_at(msg, u, v)))
        self.assertTrue(values, "no depth near the image centre")
        return values[len(values) // 2]

    def test_1_topics_have_their_types_sizes_encodings_and_frames(self):
        rgb = self.wait("camera/rgb/image_raw", Image)
        self.assertEqual((rgb.encoding, rgb.width, rgb.height, rgb.step, len(rgb.data)),
                         ("rgb8", 640, 480, 1920, 640 * 480 * 3))
        self.assertEqual(rgb.header.frame_id, OPTICAL)
        self.assertGreater(len(set(rgb.data[::997])), 20, "an image with content")
        depth = self.wait("camera/depth/image_raw", Image)
        self.assertEqual((depth.encoding, depth.width, depth.height, depth.step, len(depth.data)),
                         ("32FC1", 640, 480, 2560, 640 * 480 * 4))
        self.assertEqual(depth.header.frame_id, OPTICAL)
        zs = [depth_at(depth, u, v) for v in range(0, 480, 8) for u in range(0, 640, 8)]
        finite = [z for z in zs if not math.isnan(z)]
        self.assertGreater(len(finite), len(zs) // 2, "mostly valid depth")
        self.assertTrue(all(0.4 < z < 5.1 for z in finite), "depth within the sensor's range")
        info = self.info
        self.assertEqual((info.width, info.height, info.header.frame_id), (640, 480, OPTICAL))
        fov = 2 * math.degrees(math.atan(320 / info.K[0]))
        self.assertAlmostEqual(fov, 58.0, places=3)
        self.assertEqual(list(info.P[:3]), [info.K[0], 0.0, info.K[2]])
        cloud = self.wait("camera/depth_registered/points", PointCloud2)
        self.assertEqual((cloud.width, cloud.height, cloud.point_step, cloud.row_step, cloud.is_dense),
                         (640, 480, 32, 640 * 32, False))
        self.assertEqual(len(cloud.data), 640 * 480 * 32)
        self.assertEqual(cloud.header.frame_id, OPTICAL)
        self.assertEqual([(f.name, f.offset, f.datatype, f.count) for f in cloud.fields],
                         [("x", 0, PointField.FLOAT32, 1), ("y", 4, PointField.FLOAT32, 1),
                          ("z", 8, PointField.FLOAT32, 1), ("rgb", 16, PointField.FLOAT32, 1)])
        x, y, z = struct.unpack_from("<fff", cloud.data, (240 * 640 + 320) * 32)
        self.assertTrue(abs(z - self.centre_depth()) < 0.03, "the cloud's centre point at the depth image's")
        self.assertAlmostEqual(x, (320 - info.K[2]) / info.K[0] * z, places=5)
        scan = self.wait("scan", LaserScan)
        self.assertEqual(scan.header.frame_id, "base_laser_link")
        beams = round((scan.angle_max - scan.angle_min) / scan.angle_increment) + 1
        self.assertEqual(len(scan.ranges), beams)
        self.assertGreater(sum(1 for r in scan.ranges if math.isfinite(r)), beams // 2)

    def test_2_the_centre_depth_is_where_the_centre_ray_meets_the_world(self):
        origin, direction = self.centre_ray()
        t, name = Geometry(self.world).first_hit(origin, direction)
        self.assertEqual(name, "cereal", "the checker's own geometry: the centre ray meets the cereal box")
        measured = self.centre_depth()
        self.assertLess(abs(measured - t), 0.02, "depth %.4f, geometry %.4f (%s)" % (measured, t, name))

    def test_3_services_move_objects_and_refuse_unknown_names(self):
        rospy.wait_for_service("move_object", timeout=30.0)
        rospy.wait_for_service("set_door", timeout=30.0)
        move = rospy.ServiceProxy("move_object", MoveObject)
        door = rospy.ServiceProxy("set_door", SetDoor)
        bad = move(object="milk", furniture="table_2", dx=0.0, dy=0.0, yaw=0.0)
        self.assertFalse(bad.success)
        self.assertIn('"milk"', bad.message)
        bad = move(object="cereal", furniture="sofa", dx=0.0, dy=0.0, yaw=0.0)
        self.assertFalse(bad.success)
        self.assertIn('"sofa"', bad.message)
        bad = door(door="back_door", open=False)
        self.assertFalse(bad.success)
        self.assertIn('"back_door"', bad.message)
        self.assertTrue(door(door="entrance_door", open=False).success)
        self.assertTrue(door(door="entrance_door", open=True).success)
        ok = move(object="cereal", furniture="table_2", dx=0.2, dy=0.0, yaw=0.0)
        self.assertTrue(ok.success, ok.message)
        after = rospy.Time.now() + rospy.Duration(0.5)
        origin, direction = self.centre_ray()
        t, name = Geometry(self.world, ("cereal", "table_2", [0.2, 0.0], 0.0)).first_hit(origin, direction)
        self.assertEqual(name, "table_1", "with the box gone the centre ray meets Table 1's top")
        measured = self.centre_depth(after)
        self.assertLess(abs(measured - t), 0.02, "depth %.4f, geometry %.4f (%s)" % (measured, t, name))

    def test_4_tf_static_holds_the_camera_chain_and_the_laser(self):
        pairs = {(t.header.frame_id, t.child_frame_id): t.transform for t in self.tf.transforms}
        self.assertIn(("base_link", "camera_link"), pairs)
        self.assertIn(("base_link", "base_laser_link"), pairs)
        r = pairs[("camera_link", OPTICAL)].rotation
        self.assertAlmostEqual(abs(sum(a * b for a, b in zip((r.x, r.y, r.z, r.w), (-0.5, 0.5, -0.5, 0.5)))), 1.0,
                               places=6, msg="REP 103 optical rotation: %s" % r)
        self.assertGreater(pairs[("base_link", "camera_link")].translation.z, 0.5)

    def test_5_rosbag_record_writes_every_sensor_topic(self):
        with tempfile.TemporaryDirectory() as tmp:
            bag_path = os.path.join(tmp, "rgbd.bag")
            proc = subprocess.run(["rosbag", "record", "-O", bag_path, "--limit=2", "--duration=30"]
                                  + ["/" + t for t in TOPICS], capture_output=True, text=True, timeout=90)
            self.assertTrue(os.path.exists(bag_path), "no bag: %s %s" % (proc.stdout, proc.stderr))
            with rosbag.Bag(bag_path) as bag:
                info = bag.get_type_and_topic_info().topics
                for topic, msg_type in TOPICS.items():
                    self.assertIn("/" + topic, info, "topic missing from the bag")
                    self.assertEqual(info["/" + topic].msg_type, msg_type)
                    self.assertGreaterEqual(info["/" + topic].message_count, 1)
                _, msg, _ = next(bag.read_messages(topics=["/camera/depth/image_raw"]))
                self.assertEqual((msg.encoding, msg.width, msg.height), ("32FC1", 640, 480))


if __name__ == "__main__":
    rospy.init_node("check_rgbd_sim")
    rostest.rosrun("objsearch", "rgbd_sim_topics", CheckRgbdSim)
