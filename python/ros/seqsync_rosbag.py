#!/usr/bin/python3
"""seqsync's bag I/O through Debian's python3-rosbag (docs/ros_bags.md).

Debian bookworm's C++ rosbag headers do not compile (rosbag/bag.h includes ROS 1's
pluginlib/class_loader.hpp, but bookworm's pluginlib-dev is ROS 2's), so seqsync reads and writes
bags with the pure-Python rosbag module. This script only converts between bags and message lines;
everything else (the topic map, tf chains, stamps, resampling, gaps, errors) is C++ (seqsync_rosio).

  seqsync_rosbag.py read [--topic TOPIC]... BAG OUT [BAG OUT]...
      per bag, OUT: one JSON line {"topics": {topic: type}} (every topic of the bag), then one line
      per message of the TOPICs, in the bag's order
  seqsync_rosbag.py write BAG IN [BAG IN]...
      per bag, the message lines of IN -> BAG

Each output is written to a temporary sibling and renamed when complete, and the bags are done in
order, stopping at the first failure: the bag at fault is the first whose output does not exist.
One process handles many bags because importing the rosbag module takes a second.

A message line: {"topic", "type", "b": receive time (ns), and by type: "s" header stamp (ns),
"frame" header frame_id, "v" values, "names" (JointState), "text" (String), "tf" (TFMessage: a
list of {"s", "parent", "child", "v": [x, y, z, qw, qx, qy, qz]})}. Non-finite numbers are the
strings "nan", "inf", "-inf". Exit status: 0 done, 3 no rosbag module, 4 a BAG is not a readable
bag, 1 anything else (the message on stderr).
"""
import json
import math
import os
import sys

try:
    import rosbag
    import genpy
    from geometry_msgs.msg import PointStamped, PoseStamped, TransformStamped
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Bool, Float64, String
    from tf2_msgs.msg import TFMessage
except ImportError as e:  # python3-rosbag or a message package is not installed
    sys.stderr.write("cannot import the ROS bag modules (%s): install Debian's python3-rosbag, "
                     "python3-std-msgs, python3-geometry-msgs, python3-sensor-msgs and python3-tf2-msgs\n" % e)
    sys.exit(3)


def num(x):
    x = float(x)
    return x if math.isfinite(x) else repr(x)


def unnum(x):
    return float(x)


def ns(t):
    return t.secs * 1000000000 + t.nsecs


def to_time(n):
    return genpy.Time(n // 1000000000, n % 1000000000)


def header(line, h):
    line["s"] = ns(h.stamp)
    line["frame"] = h.frame_id


def pose_values(p, o):
    return [num(p.x), num(p.y), num(p.z), num(o.w), num(o.x), num(o.y), num(o.z)]


def message_line(topic, msg, t):
    line = {"topic": topic, "type": msg._type, "b": ns(t)}
    kind = msg._type
    if kind == "geometry_msgs/PoseStamped":
        header(line, msg.header)
        line["v"] = pose_values(msg.pose.position, msg.pose.orientation)
    elif kind == "geometry_msgs/PointStamped":
        header(line, msg.header)
        line["v"] = [num(msg.point.x), num(msg.point.y), num(msg.point.z)]
    elif kind == "sensor_msgs/JointState":
        header(line, msg.header)
        line["names"] = list(msg.name)
        line["v"] = [num(x) for x in msg.position]
    elif kind == "std_msgs/Bool":
        line["v"] = [1.0 if msg.data else 0.0]
    elif kind == "std_msgs/Float64":
        line["v"] = [num(msg.data)]
    elif kind == "std_msgs/String":
        line["text"] = msg.data
    elif kind == "tf2_msgs/TFMessage":
        line["tf"] = [{"s": ns(tr.header.stamp), "parent": tr.header.frame_id, "child": tr.child_frame_id,
                       "v": pose_values(tr.transform.translation, tr.transform.rotation)} for tr in msg.transforms]
    return line


def replace_when_done(path, fill):
    """Calls fill(tmp_path), then renames tmp_path to path; removes tmp_path on failure."""
    tmp = "%s.tmp-%d" % (path, os.getpid())
    try:
        fill(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def read(path, topics, out_path):
    try:
        bag = rosbag.Bag(path, "r")
    except Exception as e:  # rosbag.ROSBagException, a truncated file, a folder, ...
        sys.stderr.write("not a readable ROS bag: %s\n" % e)
        sys.exit(4)

    def fill(tmp):
        with bag, open(tmp, "w") as out:
            info = bag.get_type_and_topic_info().topics
            out.write(json.dumps({"topics": {name: info[name].msg_type for name in sorted(info)}}) + "\n")
            wanted = [t for t in topics if t in info]
            if wanted:
                try:
                    for topic, msg, t in bag.read_messages(topics=wanted):
                        out.write(json.dumps(message_line(topic, msg, t)) + "\n")
                except Exception as e:
                    sys.stderr.write("not a readable ROS bag: %s\n" % e)
                    sys.exit(4)

    replace_when_done(out_path, fill)


def stamped(msg, line):
    msg.header.stamp = to_time(line["s"])
    msg.header.frame_id = line.get("frame", "")


def set_pose(p, o, v):
    p.x, p.y, p.z = unnum(v[0]), unnum(v[1]), unnum(v[2])
    o.w, o.x, o.y, o.z = unnum(v[3]), unnum(v[4]), unnum(v[5]), unnum(v[6])


def line_message(line):
    kind = line["type"]
    v = line.get("v", [])
    if kind == "geometry_msgs/PoseStamped":
        msg = PoseStamped()
        stamped(msg, line)
        set_pose(msg.pose.position, msg.pose.orientation, v)
    elif kind == "geometry_msgs/PointStamped":
        msg = PointStamped()
        stamped(msg, line)
        msg.point.x, msg.point.y, msg.point.z = unnum(v[0]), unnum(v[1]), unnum(v[2])
    elif kind == "sensor_msgs/JointState":
        msg = JointState()
        stamped(msg, line)
        msg.name = list(line["names"])
        msg.position = [unnum(x) for x in v]
    elif kind == "std_msgs/Bool":
        msg = Bool(data=bool(unnum(v[0]) != 0.0))
    elif kind == "std_msgs/Float64":
        msg = Float64(data=unnum(v[0]))
    elif kind == "std_msgs/String":
        msg = String(data=line["text"])
    elif kind == "tf2_msgs/TFMessage":
        msg = TFMessage()
        for tr in line["tf"]:
            ts = TransformStamped()
            ts.header.stamp = to_time(tr["s"])
            ts.header.frame_id = tr["parent"]
            ts.child_frame_id = tr["child"]
            set_pose(ts.transform.translation, ts.transform.rotation, tr["v"])
            msg.transforms.append(ts)
    else:
        raise ValueError("unsupported message type %r" % kind)
    return msg


def write(path, in_path):
    def fill(tmp):
        with rosbag.Bag(tmp, "w") as bag, open(in_path) as lines:
            for text in lines:
                if text.strip():
                    line = json.loads(text)
                    bag.write(line["topic"], line_message(line), to_time(line["b"]))

    replace_when_done(path, fill)


def main(argv):
    usage = "usage: seqsync_rosbag.py read [--topic TOPIC]... BAG OUT [BAG OUT]... | write BAG IN [BAG IN]...\n"
    if not argv or argv[0] not in ("read", "write"):
        sys.stderr.write(usage)
        return 1
    mode, rest, topics = argv[0], argv[1:], []
    while mode == "read" and len(rest) >= 2 and rest[0] == "--topic":
        topics.append(rest[1])
        rest = rest[2:]
    if not rest or len(rest) % 2:
        sys.stderr.write(usage)
        return 1
    for i in range(0, len(rest), 2):
        if mode == "read":
            read(rest[i], topics, rest[i + 1])
        else:
            write(rest[i], rest[i + 1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
