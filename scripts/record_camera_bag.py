#!/usr/bin/python3
"""Records a short camera stream into a bag (run by scripts/record-camera-bag.sh, beside a running rgbd_sim):
FRAMES colour frames (camera/rgb/image_raw) with the depth image of the same stamp (camera/depth/image_raw,
converted from 32FC1 metres to 16UC1 millimetres so that the bag stays small), the camera_info, every /tf
message from the first frame's stamp on and the latched /tf_static; written with bz2 compression."""
import array
import struct
import sys
import threading

import rosbag
import rospy
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

FRAMES = 2


def millimetres(depth):
    """A 32FC1 depth image (m, NaN: none) as 16UC1 (mm, 0: none)."""
    n = depth.width * depth.height
    metres = struct.unpack("<%df" % n, bytes(depth.data))
    mm = array.array("H", (int(round(d * 1000.0)) if d == d and 0.0 < d < 65.0 else 0 for d in metres))
    out = Image(header=depth.header, height=depth.height, width=depth.width, encoding="16UC1",
                is_bigendian=0, step=2 * depth.width)
    out.data = mm.tobytes()
    return out


def main():
    path = sys.argv[1]
    rospy.init_node("record_camera_bag")
    lock = threading.Lock()
    images, depths, tf, tf_static, info = [], {}, [], [], []
    done = threading.Event()

    def on_image(m):
        with lock:
            if len(images) < FRAMES:
                images.append(m)

    def on_depth(m):
        with lock:
            depths[m.header.stamp.to_nsec()] = m
            if len(images) == FRAMES and all(i.header.stamp.to_nsec() in depths for i in images):
                done.set()

    def on_tf(m):
        with lock:
            tf.append(m)

    rospy.Subscriber("camera/rgb/image_raw", Image, on_image)
    rospy.Subscriber("camera/depth/image_raw", Image, on_depth)
    rospy.Subscriber("camera/rgb/camera_info", CameraInfo, lambda m: info.append(m))
    rospy.Subscriber("/tf", TFMessage, on_tf)
    rospy.Subscriber("/tf_static", TFMessage, lambda m: tf_static.append(m))
    if not done.wait(120.0):
        sys.exit("record_camera_bag: no %d frames with depth in 120 s" % FRAMES)
    rospy.sleep(0.5)
    with lock:
        first = images[0].header.stamp
        # tf from shortly before the first frame, so that a lookup at its stamp can interpolate.
        tf_kept = [m for m in tf if m.transforms and m.transforms[0].header.stamp >= first - rospy.Duration(1.0)]
        if not tf_static or not info:
            sys.exit("record_camera_bag: no /tf_static or camera_info received")
        start = min([first] + [m.transforms[0].header.stamp for m in tf_kept])
        with rosbag.Bag(path, "w", compression="bz2") as bag:
            # Latched, as tf_static is: rosbag play then latches it too.
            latched = {"topic": "/tf_static", "type": TFMessage._type, "md5sum": TFMessage._md5sum,
                       "message_definition": TFMessage._full_text, "callerid": "/record_camera_bag",
                       "latching": "1"}
            for m in tf_static:
                bag.write("/tf_static", m, start, connection_header=latched)
            bag.write("/camera/rgb/camera_info", info[0], start)
            for m in tf_kept:
                bag.write("/tf", m, m.transforms[0].header.stamp)
            for im in images:
                bag.write("/camera/depth/image_raw", millimetres(depths[im.header.stamp.to_nsec()]), im.header.stamp)
                bag.write("/camera/rgb/camera_info", info[-1], im.header.stamp)
                bag.write("/camera/rgb/image_raw", im, im.header.stamp)
    print("record_camera_bag: %d frames, %d tf messages -> %s" % (len(images), len(tf_kept), path))


if __name__ == "__main__":
    main()
