"""The fault suite's good cloud for the mapper (tests/faults/nodes.yaml): a 10 x 10 organised XYZ cloud of a
wall 1 m ahead in the map frame itself (no tf needed), unstamped so that it never turns stale while the suite
sends it again after the malformed variants."""
import struct

from sensor_msgs.msg import PointCloud2, PointField


def wall_cloud():
    msg = PointCloud2()
    msg.header.frame_id = "map"
    msg.height, msg.width = 10, 10
    msg.fields = [PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1)
                  for k, n in enumerate("xyz")]
    msg.is_bigendian = False
    msg.point_step = 12
    msg.row_step = 12 * msg.width
    msg.data = b"".join(struct.pack("<fff", 1.0, -0.25 + 0.05 * i, 0.3 + 0.05 * j)
                        for j in range(msg.height) for i in range(msg.width))
    msg.is_dense = True
    return msg
