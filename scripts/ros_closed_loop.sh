#!/usr/bin/env bash
# The closed loop over ROS in one command (docs/ros.md): demonstrations recorded as rosbags by
# `seqsync ros teach`, imported with `seqsync import rosbag`, learned with `seqsync learn`, then per
# trial `seqsync ros sim` and `seqsync ros executor` on one private rosmaster (a free loopback
# port), with a random start offset of one flow and a jittered box. Prints one line per trial and a
# summary; exit 0 when at least 90% of the trials succeed (9 of 10), 1 otherwise, 2 on bad usage.
#
#   scripts/ros_closed_loop.sh [--trials N] [--scene NAME|FILE] [--demos N] [--seed S] [--rate X]
#                              [--max-offset S] [--csv] [--keep DIR] [--seqsync PATH]
#
#   --trials N      trials (default 10)            --scene   scene (default box)
#   --demos N       demonstrations (default 6)     --seed S  seed of teacher and trials (default 1)
#   --rate X        the sim's pace, x real time (default 2)
#   --max-offset S  one flow starts up to S s late (default 1.0; flows alternate per trial)
#   --csv           demonstrations through `seqsync teach` (CSV) instead of the rosbag route
#   --keep DIR      keep the work folder (demonstrations, model, logs) in DIR
#   --seqsync PATH  the seqsync binary (default: build/seqsync of this tree)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
trials=10 scene=box demos=6 seed=1 rate=2 max_offset=1.0 route=bag keep="" seqsync="$root/build/seqsync"
usage() { sed -n '8,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --trials) trials="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --demos) demos="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --rate) rate="$2"; shift 2 ;;
    --max-offset) max_offset="$2"; shift 2 ;;
    --csv) route=csv; shift ;;
    --keep) keep="$2"; shift 2 ;;
    --seqsync) seqsync="$2"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "ros_closed_loop: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ "$trials" =~ ^[1-9][0-9]*$ ]] || { echo "ros_closed_loop: --trials must be a positive integer" >&2; exit 2; }
[[ -x "$seqsync" ]] || { echo "ros_closed_loop: $seqsync is not built (cmake --build build)" >&2; exit 2; }
"$seqsync" ros sim --help >/dev/null 2>&1 || { echo "ros_closed_loop: $seqsync was built without SEQSYNC_BUILD_ROS" >&2; exit 2; }

source "$root/scripts/ros_fixture.sh"
work="$ROS_TMP/work"
if [[ -n "$keep" ]]; then work="$keep"; fi
mkdir -p "$work"
ros_fixture_start
echo "ros_closed_loop: master $ROS_MASTER_URI, work folder $work" >&2

# 1. Demonstrations and the topic map.
if [[ "$route" == bag ]]; then
  "$seqsync" ros teach --scene "$scene" --demos "$demos" --seed "$seed" -o "$work/bags" --force >&2
  "$seqsync" import rosbag "$work"/bags/*.bag --map "$work/bags/map.json" -o "$work/set" --force >&2
  map="$work/bags/map.json"
else
  "$seqsync" teach "$scene" --demos "$demos" --seed "$seed" -o "$work/set" >&2
  # The scene's topic map, as ros teach writes it beside one bag.
  "$seqsync" ros teach --scene "$scene" --demos 1 -o "$work/map_bag" --force >&2
  map="$work/map_bag/map.json"
fi
# 2. The model.
"$seqsync" learn "$work/set" -o "$work/model.json" >&2

# 3. The trials: a fresh sim and executor each, on the one master.
flows=($(/usr/bin/python3 -c 'import json,sys; print(" ".join(f["name"] for f in json.load(open(sys.argv[1]))["task"]["flows"]))' "$map"))
successes=0
for ((k = 1; k <= trials; k++)); do
  late="${flows[$(((k - 1) % ${#flows[@]}))]}"
  offset="$(/usr/bin/python3 -c 'import random,sys; print("%.3f" % random.Random(int(sys.argv[1]) * 1000 + int(sys.argv[2])).uniform(0, float(sys.argv[3])))' "$seed" "$k" "$max_offset")"
  ros_bg "sim_$k" "$seqsync" ros sim --scene "$scene" --start-jitter --seed "$((seed * 1000 + k))" --rate "$rate" \
    --model "$work/model.json" --json
  ros_bg "executor_$k" "$seqsync" ros executor "$work/model.json" --map "$map" --wait-start --start "$late=$offset"
  rc=0
  ros_wait "sim_$k" || rc=$?
  ros_stop "executor_$k"
  cp "$ROS_TMP/sim_$k.log" "$work/sim_$k.json" 2>/dev/null || true
  outcome="$(/usr/bin/python3 -c 'import json,sys
try:
    r = json.loads(open(sys.argv[1]).read()[open(sys.argv[1]).read().index("{"):].rsplit("}", 1)[0] + "}")
    print("%s%s after %.2f s" % (r["outcome"], "" if r["reason"] is None else " (" + r["reason"] + ")", r["time"]))
except Exception:
    print("no outcome (see the log)")' "$ROS_TMP/sim_$k.log")"
  if [[ $rc -eq 0 ]]; then successes=$((successes + 1)); fi
  printf 'trial %2d: %s; %s starts %s s late\n' "$k" "$outcome" "$late" "$offset"
done
need=$(((trials * 9 + 9) / 10))
echo "ros_closed_loop: $successes of $trials trials succeeded over ROS (need $need)"
[[ $successes -ge $need ]]
