"""Sensor input that is well-formed but cannot be used (issue #15 item 5), for the fault suite's `good_from` and
`meaning` (tests/faults/nodes.yaml, object_recognition_3d in its loop mode): the good message is a cloud of the
recorded drive, and the cases are that cloud with a sensor frame tf does not know, stamped after the newest
transform of the robot (stale tf), stamped before tf's history, and without a frame. Each must be skipped with a
log line naming the problem (the regular expression of the triple), and the node must answer the next good cloud."""
import copy
import os

import rosbag
import rospy

BAG = os.path.join(os.path.dirname(os.path.realpath(__file__)), "data", "kitchen_sensors.bag")


def table_cloud():
    """The bag's first cloud (at table_1_south, facing table_1) decimated to every fourth row and column, so that
    the fault suite's many variants are recognised quickly, stamped now."""
    with rosbag.Bag(BAG) as bag:
        msg = next(m for _, m, _ in bag.read_messages(topics=["/camera/depth_registered/points"]))
    rows = []
    for r in range(0, msg.height, 4):
        row = msg.data[r * msg.row_step:(r + 1) * msg.row_step]
        rows.append(b"".join(row[c * msg.point_step:(c + 1) * msg.point_step] for c in range(0, msg.width, 4)))
    msg.height, msg.width = len(rows), (msg.width + 3) // 4
    msg.row_step = msg.width * msg.point_step
    msg.data = b"".join(rows)
    msg.header.stamp = rospy.Time.now()
    return msg


def _with(good, frame_id=None, shift=0.0):
    msg = copy.deepcopy(good)
    if frame_id is not None:
        msg.header.frame_id = frame_id
    msg.header.stamp = good.header.stamp + rospy.Duration(shift)
    return msg


def tf_problems(good):
    """(label, message, reason) for every tf problem of the cloud `good` (tf knows its frame at its stamp, give or
    take the node's ~tf_tolerance, which the table sets to 30 s: the suite stamps the good cloud and the transforms
    sent before it at different moments)."""
    return [
        ("sensor frame not in tf", _with(good, frame_id="camera_ghost_optical_frame"),
         r"'camera_ghost_optical_frame' is unknown to tf"),
        ("stale tf: the cloud 100 s after the robot's newest transform", _with(good, shift=100.0),
         r"'map' <- 'base_link' is \d+\.\d+ s older than the data"),
        ("the cloud 100 s before tf's history", _with(good, shift=-100.0),
         r"data is \d+\.\d+ s older than tf's history of 'map' <- 'base_link'"),
        ("no frame_id", _with(good, frame_id=""), r"no frame_id"),
    ]


def camera_info_problems(good):
    """(label, message, reason) for camera_info messages whose intrinsics cannot be used: a zero K (no focal
    length), a NaN and a negative focal length."""
    cases = []
    for label, k in (("zero K", [0.0] * 9), ("fx NaN", [float("nan")] + list(good.K[1:])),
                     ("fy negative", list(good.K[:4]) + [-abs(good.K[4])] + list(good.K[5:]))):
        msg = copy.deepcopy(good)
        msg.K = k
        cases.append((label, msg, r"camera_info ignored: .*K \[.*\] has no usable focal lengths"))
    return cases
