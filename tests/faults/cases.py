"""Malformed variants of a good ROS message, generated from the message definition (rospy's `__slots__` and
`_slot_types`), never written by hand: every float field NaN, ±inf, negative, tiny and huge; every integer at its
extremes; every bool flipped; every string empty, unknown, huge and odd; every time (stamps) zero, far future and
far past; every variable-length array empty, huge, one longer and one shorter. A header's `frame_id` is a
string, so unknown frames come with the unknown names.

`variants(good)` yields `(label, message)` pairs; `label` names the field path and the change, e.g.
`detections[0].confidence=nan`."""
import copy
import math

import genpy
import roslib.message

FLOATS = ("float32", "float64")
INTS = {
    "int8": (-(2 ** 7), 2 ** 7 - 1), "uint8": (0, 2 ** 8 - 1), "char": (0, 2 ** 8 - 1), "byte": (-(2 ** 7), 2 ** 7 - 1),
    "int16": (-(2 ** 15), 2 ** 15 - 1), "uint16": (0, 2 ** 16 - 1),
    "int32": (-(2 ** 31), 2 ** 31 - 1), "uint32": (0, 2 ** 32 - 1),
    "int64": (-(2 ** 63), 2 ** 63 - 1), "uint64": (0, 2 ** 64 - 1),
}
FLOAT_VALUES = (("nan", math.nan), ("inf", math.inf), ("-inf", -math.inf), ("-1", -1.0), ("1e-9", 1e-9),
                ("1e30", 1e30))
STRING_VALUES = (("empty", ""), ("unknown", "no_such_name"), ("huge", "x" * 10000), ("odd", "ü/../ \t\"'"))
# Seconds of the far-future and far-past stamps (the future one is uint32's largest second, year 2106).
FUTURE_SECS = 2 ** 32 - 1
PAST_SECS = 1
HUGE_ARRAY = 10000
HUGE_BYTES = 200000


def split_array(type_name):
    """('float64', None) for a scalar, ('float64', -1) for float64[], ('float64', 36) for float64[36]."""
    if type_name.endswith("]"):
        base, size = type_name[:-1].split("[")
        return base, int(size) if size else -1
    return type_name, None


def _get(msg, path):
    for step in path:
        msg = msg[step] if isinstance(step, int) else getattr(msg, step)
    return msg


def _set(msg, path, value):
    parent = _get(msg, path[:-1])
    step = path[-1]
    if isinstance(step, int):
        if isinstance(parent, (bytes, tuple)):
            items = list(parent)
            items[step] = value
            _set(msg, path[:-1], bytes(items) if isinstance(parent, bytes) else tuple(items))
        else:
            parent[step] = value
    else:
        setattr(parent, step, value)


def label_of(path):
    out = ""
    for step in path:
        out += "[%d]" % step if isinstance(step, int) else ("." if out else "") + step
    return out


def _scalar_changes(base, value):
    """(suffix, new value) pairs for one scalar field of type `base` holding `value`."""
    if base in FLOATS:
        return list(FLOAT_VALUES)
    if base in INTS:
        lo, hi = INTS[base]
        return [(str(v), v) for v in (lo, hi) if v != value]
    if base == "bool":
        return [("flipped", not value)]
    if base == "string":
        return list(STRING_VALUES)
    if base in ("time", "duration"):
        cls = genpy.Time if base == "time" else genpy.Duration
        return [("zero", cls(0, 0)), ("future", cls(FUTURE_SECS, 0)), ("past", cls(PAST_SECS, 0))]
    return []


def _fields(msg, path, type_name):
    """Every (path, type) under `msg` (a message, scalar or array), depth first; array elements by their first
    element only (each element has the same type)."""
    yield path, type_name
    base, size = split_array(type_name)
    value = _get(msg, path)
    if size is not None:
        if len(value) > 0 and not isinstance(value, bytes):
            yield from _fields(msg, path + [0], base)
        return
    if "/" in type_name and hasattr(value, "_slot_types"):
        for name, t in zip(value.__slots__, value._slot_types):
            yield from _fields(msg, path + [name], t)


def _resized(value, base, how):
    """The array `value` (a list, tuple or bytes) emptied, made huge, one longer or one shorter."""
    items = list(value)
    if how == "empty":
        items = []
    elif how == "huge":
        if not items:
            return None
        n = HUGE_BYTES if isinstance(value, bytes) else HUGE_ARRAY
        items = [copy.deepcopy(items[0]) for _ in range(n)] if "/" in base else [items[0]] * n
    elif how == "longer":
        if not items:
            return None
        items = items + [copy.deepcopy(items[-1])]
    elif how == "shorter":
        if not items:
            return None
        items = items[:-1]
    return bytes(items) if isinstance(value, bytes) else items


def variants(good):
    """Every malformed variant of the message `good` (which is left unchanged), as (label, message)."""
    top = [(name, t) for name, t in zip(good.__slots__, good._slot_types)]
    for name, t in top:
        for path, type_name in _fields(good, [name], t):
            base, size = split_array(type_name)
            value = _get(good, path)
            if size is not None:
                if size >= 0:
                    continue  # a fixed-length array cannot change length on the wire
                for how in ("empty", "huge", "longer", "shorter"):
                    new = _resized(value, base, how)
                    if new is None or (how == "empty" and len(value) == 0):
                        continue
                    msg = copy.deepcopy(good)
                    _set(msg, path, new)
                    yield "%s %s" % (label_of(path), how), msg
                continue
            for suffix, new in _scalar_changes(base, value):
                msg = copy.deepcopy(good)
                _set(msg, path, new)
                yield "%s=%s" % (label_of(path), suffix), msg


def message_class(type_name):
    """The rospy class of `pkg/Name` (a message) or of a service's request and response."""
    cls = roslib.message.get_message_class(type_name)
    if cls is None:
        raise ValueError("no Python class for message type %s (is it built with genpy?)" % type_name)
    return cls


def service_class(type_name):
    cls = roslib.message.get_service_class(type_name)
    if cls is None:
        raise ValueError("no Python class for service type %s (is it built with genpy?)" % type_name)
    return cls


def fill(msg, values, now):
    """Sets the fields of `msg` from the nested dict `values` (a YAML mapping): lists of mappings become arrays
    of messages, the string "$now" in a time field is the present time `now`."""
    for name, v in values.items():
        if name not in msg.__slots__:
            raise ValueError("%s has no field %s" % (msg._type, name))
        t = dict(zip(msg.__slots__, msg._slot_types))[name]
        base, size = split_array(t)
        if base in ("time", "duration"):
            setattr(msg, name, now if v == "$now" else genpy.Time(float(v)) if base == "time" else genpy.Duration(float(v)))
        elif size is not None and "/" in base:
            cls = message_class(base)
            setattr(msg, name, [fill(cls(), item, now) for item in v])
        elif size is not None and base in ("uint8", "char"):
            setattr(msg, name, bytes(v))
        elif "/" in base or base == "Header":
            fill(getattr(msg, name), v, now)
        else:
            setattr(msg, name, v)
    return msg
