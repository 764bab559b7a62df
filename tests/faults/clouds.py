"""Semantically malformed variants of a good sensor_msgs/PointCloud2 (issue #15 item 5): each is well-formed on the
wire but wrong in meaning, so a node must refuse it with the reason in its log and skip it (an answer such as
"absent" would be evidence the sensor never gave). Generated from the good cloud's own layout, never written
by hand: its x/y/z fields removed or retyped, its point_step too small or too large, its data one point longer
or shorter than declared, every point NaN.

`malformed(good)` returns `(label, message, reason)` triples; `reason` is a regular expression (searched,
case-insensitive) the node's log line must match: it names what is wrong."""
import copy
import math
import struct

from sensor_msgs.msg import PointField


def _field(msg, name):
    return next(f for f in msg.fields if f.name == name)


def _with(good, **changes):
    msg = copy.deepcopy(good)
    for k, v in changes.items():
        setattr(msg, k, v)
    return msg


def _all_nan(good):
    """The good cloud with the x, y and z of every point NaN (the layout unchanged)."""
    data = bytearray(good.data)
    nan = struct.pack("<f" if not good.is_bigendian else ">f", math.nan)
    offsets = [_field(good, n).offset for n in "xyz"]
    for row in range(good.height):
        for col in range(good.width):
            base = row * good.row_step + col * good.point_step
            for off in offsets:
                data[base + off:base + off + 4] = nan
    return _with(good, data=bytes(data), is_dense=False)


def malformed(good):
    """Every semantically malformed variant of the cloud `good` (left unchanged), as (label, message, reason)."""
    cases = []
    for name in "xyz":
        cases.append(("fields without %s" % name,
                      _with(good, fields=[copy.deepcopy(f) for f in good.fields if f.name != name]),
                      r"\b%s\b" % name))
    cases.append(("no fields", _with(good, fields=[]), r"field"))
    retyped = copy.deepcopy(good)
    _field(retyped, "z").datatype = PointField.FLOAT64
    cases.append(("z as FLOAT64", retyped, r"\bz\b|datatype|float"))
    # point_step too small for the fields (rows and data shrunk to match, so only the step is wrong).
    last = max(f.offset for f in good.fields if f.name in "xyz")
    step = last  # the last field no longer fits
    rows = b"".join(good.data[r * good.row_step:r * good.row_step + good.width * step] for r in range(good.height))
    cases.append(("point_step %d < fields" % step,
                  _with(good, point_step=step, row_step=good.width * step, data=rows), r"point_step|offset|fit"))
    # point_step larger than a row allows (data as declared by height x row_step).
    cases.append(("point_step %d > row_step/width" % (good.point_step * 2),
                  _with(good, point_step=good.point_step * 2), r"point_step|row_step"))
    cases.append(("data one point longer",
                  _with(good, data=bytes(good.data) + bytes(good.data[:good.point_step])), r"bytes|data|size"))
    cases.append(("data one point shorter",
                  _with(good, data=bytes(good.data[:-good.point_step])), r"bytes|data|size"))
    cases.append(("all NaN", _all_nan(good), r"nan|finite|no (valid )?points?"))
    return cases
