#!/usr/bin/python3
"""rostest checker: object_recognition_3d answers a PointCloud2 of the milk carton with one detection of the carton
at its centroid. The model is read here from its PCD file (binary_compressed: LZF, one field after another)."""
import math
import os
import struct
import threading
import unittest

import rospy
import rostest
from objsearch_msgs.msg import DetectionArray
from sensor_msgs.msg import PointCloud2, PointField


def lzf_decompress(data, size):
    """liblzf's format: a control byte below 32 copies that many + 1 literal bytes, otherwise it is a back
    reference (length in its top 3 bits, extended by a byte when 7; offset in its low 5 bits and the next byte)."""
    out = bytearray()
    i = 0
    while i < len(data):
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            out += data[i:i + ctrl + 1]
            i += ctrl + 1
            continue
        length = ctrl >> 5
        if length == 7:
            length += data[i]
            i += 1
        ref = len(out) - ((ctrl & 0x1F) << 8) - data[i] - 1
        i += 1
        for _ in range(length + 2):
            out.append(out[ref])
            ref += 1
    if len(out) != size:
        raise ValueError("LZF data decompressed to %d bytes, %d expected" % (len(out), size))
    return bytes(out)


def read_xyz_pcd(path):
    """The points of a binary_compressed PCD file with exactly the float fields x y z."""
    with open(path, "rb") as f:
        blob = f.read()
    header = {}
    offset = 0
    while True:
        end = blob.index(b"\n", offset)
        words = blob[offset:end].decode("ascii").split()
        offset = end + 1
        if words and not words[0].startswith("#"):
            header[words[0]] = words[1:]
        if words and words[0] == "DATA":
            break
    if header["FIELDS"] != ["x", "y", "z"] or header["DATA"] != ["binary_compressed"]:
        raise ValueError("%s: expected binary_compressed x y z, got %s" % (path, header))
    n = int(header["POINTS"][0])
    compressed, size = struct.unpack_from("<II", blob, offset)
    raw = lzf_decompress(blob[offset + 8:offset + 8 + compressed], size)
    columns = [struct.unpack_from("<%df" % n, raw, 4 * n * k) for k in range(3)]
    return list(zip(*columns))


def cloud_msg(points, frame):
    msg = PointCloud2()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name, 4 * k, PointField.FLOAT32, 1) for k, name in enumerate("xyz")]
    msg.is_bigendian = False
    msg.point_step, msg.row_step = 12, 12 * len(points)
    msg.data = b"".join(struct.pack("<3f", *p) for p in points)
    msg.is_dense = True
    return msg


def milk_cloud():
    """The milk carton model as a PointCloud2 in a camera optical frame (the fault suite's good message)."""
    here = os.path.dirname(os.path.realpath(__file__))
    return cloud_msg(read_xyz_pcd(os.path.join(here, "..", "ffi", "pcl-sys", "tests", "data", "milk.pcd")),
                     "camera_rgb_optical_frame")


class CheckObjectRecognition3d(unittest.TestCase):
    def test_the_milk_carton_is_found_at_its_centroid(self):
        points = read_xyz_pcd(rospy.get_param("~model"))
        self.assertEqual(len(points), 13704)
        centroid = [sum(p[k] for p in points) / len(points) for k in range(3)]
        answers = []
        got = threading.Event()

        def keep(msg):
            answers.append(msg)
            got.set()

        sub = rospy.Subscriber("detections", DetectionArray, keep)
        pub = rospy.Publisher("points", PointCloud2, queue_size=1)
        deadline = rospy.Time.now() + rospy.Duration(60.0)
        # The node reads its model and checks it first: publish until it answers.
        while not got.wait(2.0):
            self.assertLess(rospy.Time.now(), deadline, "no DetectionArray on /detections within 60 s")
            pub.publish(cloud_msg(points, "camera_rgb_optical_frame"))
        sub.unregister()

        msg = answers[0]
        self.assertEqual(msg.header.frame_id, "camera_rgb_optical_frame")
        self.assertEqual(list(msg.searched), ["milk_1"])
        self.assertFalse(msg.has_sensor_pose_map)
        self.assertEqual(len(msg.detections), 1)
        d = msg.detections[0]
        self.assertEqual((d.object_class, d.instance_id, d.detector),
                         ("milk", "milk_1", "pcl_correspondence_grouping"))
        self.assertGreater(d.confidence, 0.99)
        p = d.pose_sensor.position
        for got_k, want_k in zip((p.x, p.y, p.z), centroid):
            self.assertAlmostEqual(got_k, want_k, delta=1e-3)
        q = d.pose_sensor.orientation
        self.assertAlmostEqual(abs(q.w), 1.0, delta=1e-4)
        self.assertAlmostEqual(d.range, math.sqrt(sum(c * c for c in centroid)), delta=1e-3)
        self.assertAlmostEqual(d.bearing, math.atan2(-centroid[0], centroid[2]), delta=1e-3)
        self.assertFalse(d.has_pose_map)


if __name__ == "__main__":
    rospy.init_node("check_object_recognition_3d")
    rostest.rosrun("objsearch", "check_object_recognition_3d", CheckObjectRecognition3d)
