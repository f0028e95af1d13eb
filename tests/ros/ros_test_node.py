#!/usr/bin/env python3
"""The ROS tests' helper node (rospy): feeds a demonstration CSV to `seqsync ros executor` through
the topics of a topic map, and records what the executor publishes.

  feed   CSV MAP OUT.json [--sim-time T0] [--wall-rate HZ] [--from K] [--to N] [--nan K:N]
         Publishes sample by sample. --sim-time: /clock = T0 + t before each sample, the sources,
         the trigger source (the map's first non-tf source) last, then waits a little, so an
         executor with --tick-on on that topic steps exactly once per sample (the test of its
         decisions). The executor runs with --wait-start: the feeder first brings its clock and
         inputs to the first sample's time, then publishes /seqsync/start. --wall-rate: paced at HZ in wall time, no /clock (the stale test). Records
         every /seqsync/<flow>/mp (with the sample index being fed), goal and status.
         --shuffle-joints: JointState messages list their joints in an order that changes from
         message to message (as given, reversed, an unknown joint first), as drivers may.
  listen MAP OUT.json --until-mp FLOW=MP... [--timeout S]
         Records the executor's outputs (wall receive times) until every named flow runs its MP.
Record: {"mp": [[flow, mp, sample, wall]], "goal": [[flow, stamp, x, y, z, wall]],
         "status": [[stamp, {flow: status}, {flow: stale_input}, wall]]}
"""
import argparse
import csv
import json
import math
import sys
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped, TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Empty, Float64, String
from tf2_msgs.msg import TFMessage

TYPES = {"geometry_msgs/PoseStamped": PoseStamped, "geometry_msgs/PointStamped": PointStamped,
         "sensor_msgs/JointState": JointState, "std_msgs/Bool": Bool, "std_msgs/Float64": Float64}


class Recorder:
    def __init__(self, flows):
        self.sample = -1
        self.rec = {"mp": [], "goal": [], "status": []}
        self.current = {}
        self.last_status = None
        self.last_tick = None  # the stamp of the latest status, a step's or not
        self.subs = []
        for f in flows:
            self.subs.append(rospy.Subscriber("/seqsync/%s/mp" % f, String, self.on_mp, f, tcp_nodelay=True))
            self.subs.append(rospy.Subscriber("/seqsync/%s/goal" % f, PointStamped, self.on_goal, f, tcp_nodelay=True))
        self.subs.append(rospy.Subscriber("/seqsync/status", DiagnosticArray, self.on_status, tcp_nodelay=True))

    def on_mp(self, m, flow):
        self.current[flow] = m.data
        self.rec["mp"].append([flow, m.data, self.sample, time.time()])

    def on_goal(self, m, flow):
        self.rec["goal"].append([flow, m.header.stamp.to_sec(), m.point.x, m.point.y, m.point.z, time.time()])

    def on_status(self, m):
        st, stale = {}, {}
        for s in m.status:
            flow = s.name.split("/", 1)[1]
            st[flow] = s.message
            stale[flow] = next((kv.value for kv in s.values if kv.key == "stale_input"), "")
        self.rec["status"].append([m.header.stamp.to_sec(), st, stale, time.time()])
        self.last_tick = m.header.stamp.to_sec()
        # A step's status (the lockstep waits for one): not the status of a trigger that came
        # before the executor started (/seqsync/start not yet received), which steps nothing.
        if any(v != "not_started" for v in st.values()):
            self.last_status = m.header.stamp.to_sec()

    def save(self, path):
        with open(path, "w") as f:
            json.dump(self.rec, f)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = [[float(v) if i < len(header) and not header[i].startswith("label:") else v for i, v in enumerate(r)]
            for r in rows[1:] if r]
    return header, data


def wait_for(pred, seconds, what):
    end = time.time() + seconds
    while not pred():
        if time.time() > end or rospy.is_shutdown():
            sys.exit("ros_test_node: timed out waiting for " + what)
        time.sleep(0.02)


def feed(args):
    topic_map = json.load(open(args.map))
    task = topic_map["task"]
    flows = [f["name"] for f in task["flows"]]
    rospy.init_node("seqsync_test_feeder", disable_signals=True)
    rec = Recorder(flows)
    header, data = read_csv(args.csv)
    col = {name: i for i, name in enumerate(header)}
    sim_time = args.sim_time is not None
    clock = rospy.Publisher("/clock", Clock, queue_size=10, tcp_nodelay=True) if sim_time else None
    start = rospy.Publisher("/seqsync/start", Empty, queue_size=1, latch=True)
    tf = rospy.Publisher("/tf", TFMessage, queue_size=100, tcp_nodelay=True)
    sources = []
    for s in topic_map["sources"]:
        pub = tf if "tf" in s else rospy.Publisher(s["topic"], TYPES[s["type"]], queue_size=100, tcp_nodelay=True)
        sources.append((s, pub))
    trigger = next(i for i, (s, _) in enumerate(sources) if "tf" not in s)
    order = [i for i in range(len(sources)) if i != trigger] + [trigger]
    # Every source has its subscriber (the executor), and the executor's outputs are connected.
    wait_for(lambda: all(p.get_num_connections() > 0 for _, p in sources), 20, "the executor's subscriptions")
    wait_for(lambda: all(sub.get_num_connections() > 0 for sub in rec.subs), 20, "the executor's outputs")
    if sim_time:  # the executor's clock: a lost first /clock would leave its time at 0
        wait_for(lambda: clock.get_num_connections() > 0, 20, "the executor's /clock subscription")
    time.sleep(0.5)
    def publish_source(i, row, k, stamp):
        s, pub = sources[i]
        vals = [row[col[f]] for f in s["features"]]
        if nan_from <= k < nan_to:
            vals = [math.nan] * len(vals)
        if "tf" in s:
            t_msg = TransformStamped()
            t_msg.header.stamp = stamp
            t_msg.header.frame_id = s["tf"]["parent"]
            t_msg.child_frame_id = s["tf"]["child"]
            t_msg.transform.translation.x, t_msg.transform.translation.y, t_msg.transform.translation.z = vals[:3]
            if len(vals) == 7:
                r = t_msg.transform.rotation
                r.w, r.x, r.y, r.z = vals[3:]
            else:
                t_msg.transform.rotation.w = 1.0
            pub.publish(TFMessage(transforms=[t_msg]))
        elif s["type"] == "geometry_msgs/PoseStamped":
            m = PoseStamped()
            m.header.stamp = stamp
            m.pose.position.x, m.pose.position.y, m.pose.position.z = vals[:3]
            if len(vals) == 7:
                m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z = vals[3:]
            else:
                m.pose.orientation.w = 1.0
            pub.publish(m)
        elif s["type"] == "geometry_msgs/PointStamped":
            m = PointStamped()
            m.header.stamp = stamp
            m.point.x, m.point.y, m.point.z = vals
            pub.publish(m)
        elif s["type"] == "sensor_msgs/JointState":
            names, positions = list(s["joints"]), list(vals)
            if args.shuffle_joints and rec.sample % 3 == 1:
                names, positions = names[::-1], positions[::-1]
            elif args.shuffle_joints and rec.sample % 3 == 2:
                names, positions = ["unmapped_joint"] + names, [1e6] + positions
            m = JointState(name=names, position=positions)
            m.header.stamp = stamp
            pub.publish(m)
        elif s["type"] == "std_msgs/Bool":
            pub.publish(Bool(data=vals[0] >= 0.5 if not math.isnan(vals[0]) else False))
        else:
            pub.publish(Float64(data=vals[0]))

    nan_from, nan_to = (int(v) for v in args.nan.split(":")) if args.nan else (-1, -1)
    first, last = args.from_sample, len(data) if args.to is None else args.to
    def stamped(latest, stamp, within=0.05):  # whether latest() reaches the stamp within 50 ms
        until = time.time() + within
        while True:
            value = latest()
            if value is not None and abs(value - stamp.to_sec()) < 1e-6:
                return True
            if time.time() >= until:
                return False
            time.sleep(0.0005)
    if sim_time:
        # Before the start, the executor's clock and inputs at the first sample's time. Topics are
        # separate connections: under load its first /clock can be handled after /seqsync/start or
        # after the sample's sources, and a start or an input at ROS time 0 would begin the run, or
        # age the input, a second early. A trigger before the start is answered by a not_started
        # status stamped with the executor's time (--wait-start): repeat until it shows this time.
        row = data[first]
        stamp = rospy.Time.from_sec(args.sim_time + row[0])
        for attempt in range(40):
            clock.publish(Clock(clock=stamp))
            time.sleep(0.003)
            for i in order:
                publish_source(i, row, first, stamp)
            if stamped(lambda: rec.last_tick, stamp):
                break
        else:
            sys.exit("ros_test_node: the executor's time never reached the first sample's")
        start.publish(Empty())
        time.sleep(0.05)
    t_wall0 = time.time()
    for k in range(first, last):
        row = data[k]
        rec.sample = k
        t = row[0]
        stamp = rospy.Time.from_sec((args.sim_time or 0.0) + t) if sim_time else rospy.Time.now()
        if sim_time:
            clock.publish(Clock(clock=stamp))
            time.sleep(0.003)
        for i in order[:-1]:
            publish_source(i, row, k, stamp)
        if sim_time:
            # Lockstep: the trigger last, once the others had time to arrive; the step it causes
            # publishes a status stamped with this sample's time. Without one (the trigger was
            # handled before the clock, or a first message on a just-connected topic was lost and
            # the executor still lacks its time or an input), publish the clock, the sample's
            # sources and the trigger again: the same values, and a step on the same time is
            # ignored, so each sample is stepped exactly once.
            time.sleep(0.003)
            for attempt in range(40):
                if attempt > 0:
                    clock.publish(Clock(clock=stamp))
                    time.sleep(0.003)
                    for i in order[:-1]:
                        publish_source(i, row, k, stamp)
                    time.sleep(0.003)
                publish_source(order[-1], row, k, stamp)
                if stamped(lambda: rec.last_status, stamp):
                    break
            else:
                sys.exit("ros_test_node: the executor did not step on sample %d" % k)
        else:
            publish_source(order[-1], row, k, stamp)
        if not sim_time:
            time.sleep(max(0.0, t_wall0 + (k - first + 1) / args.wall_rate - time.time()))
    time.sleep(0.3)
    rec.save(args.out)


def listen(args):
    topic_map = json.load(open(args.map))
    flows = [f["name"] for f in topic_map["task"]["flows"]]
    rospy.init_node("seqsync_test_listener", disable_signals=True)
    rec = Recorder(flows)
    want = dict(u.split("=", 1) for u in args.until_mp)
    end = time.time() + args.timeout
    while time.time() < end and not all(rec.current.get(f) == mp for f, mp in want.items()):
        time.sleep(0.02)
    time.sleep(0.2)
    rec.save(args.out)
    if not all(rec.current.get(f) == mp for f, mp in want.items()):
        sys.exit("ros_test_node: timed out: the flows run %s, not %s" % (rec.current, want))


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="mode", required=True)
    f = sub.add_parser("feed")
    f.add_argument("csv")
    f.add_argument("map")
    f.add_argument("out")
    f.add_argument("--sim-time", type=float)
    f.add_argument("--period", type=float, default=0.004)
    f.add_argument("--wall-rate", type=float, default=100.0)
    f.add_argument("--from", dest="from_sample", type=int, default=0)
    f.add_argument("--to", type=int)
    f.add_argument("--nan")
    f.add_argument("--shuffle-joints", action="store_true")
    lst = sub.add_parser("listen")
    lst.add_argument("map")
    lst.add_argument("out")
    lst.add_argument("--until-mp", nargs="+", default=[])
    lst.add_argument("--timeout", type=float, default=60.0)
    args = p.parse_args()
    feed(args) if args.mode == "feed" else listen(args)


if __name__ == "__main__":
    main()
