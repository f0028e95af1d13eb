#!/usr/bin/env bash
# seqsync ros executor over a real rosmaster (scripts/ros_fixture.sh), against the library's own
# Executor as `seqsync replay` runs it on the same demonstration (an independent path: no ROS).
# Usage: executor_node_test.sh SEQSYNC SOURCE_DIR MODE
#   decisions  the MPs, switch times and world-frame goals published for a fed demonstration equal
#              replay's (sim time: one step per sample), goals recomputed from model.json + CSV
#   joints     the same, with the wam's hand position arriving as a sensor_msgs/JointState whose
#              joints change order from message to message (and an unknown joint among them)
#   remap      the same, with the box pose fed on another topic and ROS arguments on the executor's
#              command line (/box/pose:=/vrpn/box, __name:=, _max_age:=): its decisions, and its name
#              and private parameter on the master
#   nan        NaN inputs for 30 samples: status rejected on those ticks, no switch, then the run goes on
#   stale      the feeding publisher is killed mid-run (SIGKILL) and a new one started later: status
#              stale within --max-age, then running again, and the run reaches the last MPs
set -euo pipefail
seqsync="$1"
src="$2"
mode="$3"
source "$src/scripts/ros_fixture.sh"
node=("/usr/bin/python3" "$src/tests/ros/ros_test_node.py")
work="$ROS_TMP"
"$seqsync" teach box --demos 6 --seed 1 -o "$work/set" 2>/dev/null
"$seqsync" learn "$work/set" -o "$work/model.json" 2>/dev/null
# The scene's topic map (the one ros sim publishes), as ros teach writes it.
"$seqsync" ros teach --scene box --demos 1 -o "$work/bags" 2>/dev/null
cp "$work/bags/map.json" "$work/map.json"
"$seqsync" replay "$work/model.json" "$work/set/demo_01.csv" --json >"$work/replay.json"
ros_fixture_start

check() {  # python3 assertions on the records: check 'CODE'
  /usr/bin/python3 - "$work" "$@" <<'PY'
import csv, json, math, sys
work = sys.argv[1]
rec = json.load(open(work + "/rec.json"))
replay = json.load(open(work + "/replay.json"))
model = json.load(open(work + "/model.json"))
rows = list(csv.reader(open(work + "/set/demo_01.csv")))
header, data = rows[0], [r for r in rows[1:] if r]
col = {n: i for i, n in enumerate(header)}
t = [float(r[0]) for r in data]
def mps(flow):
    return [m for f, m, *_ in rec["mp"] if f == flow]
def expected_mps(flow):
    return [e["mp"] for e in replay["flows"][flow]]
exec(sys.argv[2])
PY
}

case "$mode" in
  decisions | joints | remap)
    map="$work/map.json"
    feed_options=()
    executor_map="$work/map.json"
    ros_arguments=()
    if [ "$mode" = joints ]; then
      map="$work/map_joints.json"
      feed_options=(--shuffle-joints)
      /usr/bin/python3 - "$work/map.json" "$map" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
(wam,) = [s for s in m["sources"] if s.get("tf", {}).get("child") == "wam_hand"]
# Last, so /box/pose stays the feeder's first non-tf source: the one it publishes last (the tick).
m["sources"] = [s for s in m["sources"] if s is not wam] + [{
    "features": wam["features"], "topic": "/wam/joint_states", "type": "sensor_msgs/JointState",
    "joints": ["hand_x", "hand_y", "hand_z"]}]
json.dump(m, open(sys.argv[2], "w"), indent=2)
PY
      grep -q sensor_msgs/JointState "$map"
      executor_map="$map"
    fi
    if [ "$mode" = remap ]; then
      # The feeder publishes the box pose where a motion-capture driver would; the executor keeps
      # the scene's map and is told by a remapping. Without it the box pose never arrives: stale.
      map="$work/map_remap.json"
      sed 's|"/box/pose"|"/vrpn/box"|' "$work/map.json" >"$map"
      grep -q '"/vrpn/box"' "$map"
      ros_arguments=(/box/pose:=/vrpn/box __name:=arm_executor _max_age:=0.75)
    fi
    rosparam set /use_sim_time true
    # ROS arguments anywhere after the subcommand, as roslaunch appends them: here among the options.
    ros_bg executor "$seqsync" ros executor "$work/model.json" "${ros_arguments[@]}" --map "$executor_map" \
      --wait-start --tick-on /box/pose
    "${node[@]}" feed "$work/set/demo_01.csv" "$map" "$work/rec.json" --sim-time 1.0 "${feed_options[@]}"
    check '
T0 = 1.0
for flow in ("wam", "schunk"):
    assert mps(flow) == expected_mps(flow), (flow, mps(flow), expected_mps(flow))
    goals = [g for g in rec["goal"] if g[0] == flow]
    # Every fed sample gave one goal message, stamped with its (sim) time.
    assert len(goals) == len(t), (flow, len(goals), len(t))
    changes = [goals[0]] + [g for p, g in zip(goals, goals[1:]) if g[2:5] != p[2:5]]
    assert len(changes) == len(expected_mps(flow)), (flow, len(changes))
    nodes = {n["mp"]: n for n in [f for f in model["flows"] if f["name"] == flow][0]["nodes"]}
    for g, e in zip(changes, replay["flows"][flow]):
        assert abs(g[1] - T0 - e["start"]) < 1e-6, (flow, e, g)
        # The world-frame goal, by hand: the model goal, plus the frame object position at the switch.
        n = nodes[e["mp"]]
        k = min(range(len(t)), key=lambda i: abs(t[i] - e["start"]))
        off = [0.0, 0.0, 0.0] if n["goal_frame"] == "world" else [float(data[k][col[n["goal_frame"] + "." + a]]) for a in "xyz"]
        want = [n["goal"][a] + off[a] for a in range(3)]
        assert max(abs(g[2 + a] - want[a]) for a in range(3)) < 1e-9, (flow, e["mp"], g, want)
print("ok: MPs, switch times and goals equal replay and the model")
'
    if [ "$mode" = remap ]; then
      if ! rosnode list | grep -qx /arm_executor; then
        echo "executor_node_test: no node /arm_executor on the master: $(rosnode list | tr '\n' ' ')" >&2
        exit 1
      fi
      max_age="$(rosparam get /arm_executor/max_age)"
      if [ "$max_age" != 0.75 ]; then
        echo "executor_node_test: /arm_executor/max_age is '$max_age', expected 0.75" >&2
        exit 1
      fi
      echo "ok: the executor runs as /arm_executor with ~max_age 0.75"
    fi
    ;;
  nan)
    rosparam set /use_sim_time true
    ros_bg executor "$seqsync" ros executor "$work/model.json" --map "$work/map.json" --wait-start --tick-on /box/pose
    "${node[@]}" feed "$work/set/demo_01.csv" "$work/map.json" "$work/rec.json" --sim-time 1.0 --nan 300:330
    check '
T0 = 1.0
rejected = [s for s in rec["status"] if "rejected" in s[1].values()]
stamps = sorted({round(s[0] - T0, 6) for s in rejected})
assert stamps == [round(t[k], 6) for k in range(300, 330)], stamps[:3]
assert all(set(s[1].values()) == {"rejected"} for s in rejected)
# No switch while the input is rejected, and none of replay missing after it.
for f, m, k, _ in rec["mp"]:
    assert not (300 <= k < 330), (f, m, k)
for flow in ("wam", "schunk"):
    assert mps(flow) == expected_mps(flow), (flow, mps(flow))
print("ok: 30 rejected ticks, MPs held, the run completes")
'
    ;;
  stale)
    # Wall time, the executor on its steady timer; the feeder paced at 100 Hz.
    ros_bg executor "$seqsync" ros executor "$work/model.json" --map "$work/map.json" --max-age 0.3
    last_wam="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["flows"]["wam"][-1]["mp"])' "$work/replay.json")"
    last_schunk="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["flows"]["schunk"][-1]["mp"])' "$work/replay.json")"
    ros_bg listener "${node[@]}" listen "$work/map.json" "$work/rec.json" --until-mp wam="$last_wam" schunk="$last_schunk" --timeout 60
    sleep 1
    ros_bg feeder1 "${node[@]}" feed "$work/set/demo_01.csv" "$work/map.json" "$work/rec1.json" --wall-rate 100
    sleep 4.5
    killed="$(date +%s.%N)"
    kill -KILL "${ROS_PIDS[feeder1]}"
    ros_wait feeder1 || true
    sleep 1.5
    # Resumes from where the demonstration is then (the publisher was gone for 1.5 s).
    ros_bg feeder2 "${node[@]}" feed "$work/set/demo_01.csv" "$work/map.json" "$work/rec2.json" --wall-rate 100 --from 400
    ros_wait listener
    ros_wait feeder2
    check "
killed = float('$killed')
stale = [s for s in rec['status'] if 'stale' in s[1].values()]
assert stale, 'never stale'
first = min(s[3] for s in stale if s[3] > killed)
assert first - killed < 0.3 + 0.5, ('stale after', first - killed)  # max age + scheduling on a loaded machine
assert all(set(s[1].values()) == {'stale'} for s in stale if s[3] > killed)
assert any(s[2]['wam'] in ('box.x', 'wam.x', 'wam.contact') for s in stale)
after = [s for s in rec['status'] if s[3] > first + 1.6 and 'stale' not in s[1].values()]
assert after and set(after[0][1].values()) <= {'running', 'waiting'}, after[:1]
# No switch while stale; the flows end in their last MPs without an executor restart.
for f, m, k, w in rec['mp']:
    assert not (first <= w < first + 1.2), (f, m)
for flow in ('wam', 'schunk'):
    assert mps(flow)[-1] == expected_mps(flow)[-1], (flow, mps(flow))
print('ok: stale %.2f s after the kill (max age 0.3 s), resumed, the run completes' % (first - killed))
"
    ;;
  *)
    echo "executor_node_test: unknown mode $mode" >&2
    exit 2
    ;;
esac
# The executor still runs (it was never restarted); the fixture stops it and checks it is gone.
kill -0 "${ROS_PIDS[executor]}"
