#!/usr/bin/env bash
# Demonstrations through rosbags give what the CSV route gives: `ros teach` and `teach` with one
# seed record the same demonstrations; `import rosbag` of the bags gives the same set (values
# within 1e-9: the bags stamp every sample at its time, so the resampler interpolates with weight 0
# and only the nanosecond rounding of stamps could move a value), the same synchronisation points
# and models whose executors take the same decisions on the CSV demos. Then each bag and map error
# a user meets: exit 2 naming the bag or map, the topic or field, and what is wrong.
# Usage: rosbag_test.sh SEQSYNC_EXECUTABLE SOURCE_DIR [SANITIZED]
# SANITIZED=1 (the ASan build, several times slower): 3 demonstrations instead of 6.
# Skips (exit 77) without python3-rosbag, unless CI=true (then it fails).
set -euo pipefail

seqsync=${1:?usage: rosbag_test.sh SEQSYNC_EXECUTABLE SOURCE_DIR}
source_dir=${2:?usage: rosbag_test.sh SEQSYNC_EXECUTABLE SOURCE_DIR}
sanitized=${3:-0}
demos=6
[[ "$sanitized" == 1 ]] && demos=3
python=/usr/bin/python3
script="$source_dir/python/ros/seqsync_rosbag.py"
export PYTHONDONTWRITEBYTECODE=1

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

if ! "$python" -c "import rosbag, tf2_msgs.msg, geometry_msgs.msg, sensor_msgs.msg, std_msgs.msg" 2>/dev/null; then
  [[ "${CI:-}" == "true" ]] && fail "python3-rosbag is not installed (scripts/install_deps.sh installs it)"
  echo "SKIP: python3-rosbag is not installed"
  exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

# Numeric comparison of two JSON documents or two CSV folders: strings equal, numbers within TOL.
cat > compare.py <<'PY'
import csv, json, math, os, sys
tol = float(sys.argv[3])
def same(a, b, path):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not math.isclose(a, b, rel_tol=0, abs_tol=tol):
            sys.exit("%s: %r != %r" % (path, a, b))
    elif isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            sys.exit("%s: keys %s != %s" % (path, sorted(a), sorted(b)))
        for k in a:
            same(a[k], b[k], path + "." + k)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            sys.exit("%s: %d != %d items" % (path, len(a), len(b)))
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, "%s[%d]" % (path, i))
    elif a != b:
        sys.exit("%s: %r != %r" % (path, a, b))
def cell(s):
    try:
        return float(s)
    except ValueError:
        return s
a, b = sys.argv[1], sys.argv[2]
if os.path.isdir(a):
    names = sorted(n for n in os.listdir(a) if n.endswith(".csv"))
    if names != sorted(n for n in os.listdir(b) if n.endswith(".csv")):
        sys.exit("different demonstrations")
    same(json.load(open(os.path.join(a, "task.json"))), json.load(open(os.path.join(b, "task.json"))), "task.json")
    for n in names:
        same([[cell(c) for c in r] for r in csv.reader(open(os.path.join(a, n)))],
             [[cell(c) for c in r] for r in csv.reader(open(os.path.join(b, n)))], n)
else:
    same(json.load(open(a)), json.load(open(b)), os.path.basename(a))
PY
compare() { "$python" compare.py "$@" || fail "$1 and $2 differ"; }

# ---- the same demonstrations by both routes ----
"$seqsync" teach box --demos $demos --seed 1 -o csvset > /dev/null 2>&1 || fail "teach"
"$seqsync" ros teach --scene box --demos $demos --seed 1 -o bags || fail "ros teach"
for i in $(seq 1 $demos); do [[ -s bags/demo_0$i.bag ]] || fail "ros teach wrote no demo_0$i.bag"; done
[[ -s bags/map.json ]] || fail "ros teach wrote no map.json"
# ROS's own tool reads the bags (Debian's rosbag, when installed): the topics and their types.
if command -v rosbag > /dev/null; then
  rosbag info bags/demo_01.bag > info.txt || fail "rosbag info cannot read demo_01.bag"
  for want in "/tf .*tf2_msgs/TFMessage" "/box/pose .*geometry_msgs/PoseStamped" "/wam/contact .*std_msgs/Bool" \
    "/wam/joint_states .*sensor_msgs/JointState" "/seqsync/schunk/label .*std_msgs/String"; do
    grep -q "$want" info.txt || fail "rosbag info: no $want in $(cat info.txt)"
  done
fi
"$seqsync" import rosbag bags/*.bag --map bags/map.json -o bagset || fail "import rosbag"
compare csvset bagset 1e-9
"$seqsync" sync-points csvset --json > sync_csv.json || fail "sync-points csvset"
"$seqsync" sync-points bagset --json > sync_bag.json || fail "sync-points bagset"
compare sync_csv.json sync_bag.json 1e-9
"$python" -c "import json, sys; sys.exit(0 if json.load(open('sync_bag.json'))['sync_points'] else 1)" ||
  fail "no synchronisation points learned from the bags"
"$seqsync" learn csvset -o model_csv.json > /dev/null 2>&1 || fail "learn csvset"
"$seqsync" learn bagset -o model_bag.json > /dev/null 2>&1 || fail "learn bagset"
for demo in csvset/demo_0*.csv; do
  "$seqsync" replay model_csv.json "$demo" --json > replay_csv.json || fail "replay $demo"
  "$seqsync" replay model_bag.json "$demo" --json > replay_bag.json || fail "replay $demo"
  compare replay_csv.json replay_bag.json 1e-9
done
echo "same demonstrations, synchronisation points and executor decisions by both routes"

# ---- errors: exit 2 and the message ----
expect_error() {  # expect_error SUBSTRING COMMAND...
  local want=$1
  shift
  set +e
  "$@" > out.txt 2> err.txt
  local code=$?
  set -e
  [[ $code -eq 2 ]] || fail "exit $code, expected 2: $* ($(cat err.txt))"
  grep -qF -- "$want" err.txt || fail "message of '$*' lacks '$want': $(cat err.txt)"
  [[ ! -e bad_out ]] || fail "'$*' left an output folder"
}
edit_map() {  # edit_map OUT PYTHON_STATEMENTS (on m, the map)
  "$python" -c "import json; m = json.load(open('bags/map.json')); $2; json.dump(m, open('$1', 'w'))"
}
# Copies of demo_01.bag through the line format, each keeping the lines l (dicts) for which its
# Python expression holds: one read and one write of the script for all (a run takes a second).
"$python" "$script" read --topic /tf --topic /box/pose --topic /wam/contact --topic /schunk/contact \
  --topic /seqsync/wam/label --topic /seqsync/schunk/label bags/demo_01.bag lines.txt
filtered_bags() {  # filtered_bags NAME EXPR [NAME EXPR]...
  local args=()
  while [[ $# -gt 0 ]]; do
    "$python" -c "
import json
rows = [json.loads(r) for r in open('lines.txt')][1:]
open('$1.txt', 'w').writelines(json.dumps(l) + '\n' for l in rows if ($2))"
    args+=("$1" "$1.txt")
    shift 2
  done
  "$python" "$script" write "${args[@]}"
}
# No /box/pose; a gap of 0.8 s in /box/pose after t=4 s (stamps start at 1 s); no schunk labels.
filtered_bags no_box.bag "l['topic'] != '/box/pose'" \
  gap.bag "l['topic'] != '/box/pose' or not (5.0e9 < l['s'] < 5.8e9)" \
  nolabel.bag "l['topic'] != '/seqsync/schunk/label'"

expect_error "no_box.bag: /box/pose: no such topic in the bag (topics: " \
  "$seqsync" import rosbag no_box.bag --map bags/map.json -o bad_out
expect_error "gap.bag: /box/pose: no message for 0.8 s after t=4 s (limit 0.25 s; --fill-gaps interpolates)" \
  "$seqsync" import rosbag gap.bag --map bags/map.json -o bad_out
"$seqsync" import rosbag gap.bag --map bags/map.json -o filled --fill-gaps > /dev/null 2>&1 || fail "--fill-gaps"
[[ -s filled/gap.csv ]] || fail "--fill-gaps wrote no gap.csv"
expect_error "nolabel.bag: /seqsync/schunk/label: no such topic" \
  "$seqsync" import rosbag nolabel.bag --map bags/map.json -o bad_out

edit_map frame.json "m['sources'][0]['tf']['child'] = 'wam_hnd'"
expect_error "demo_01.bag: /tf: unknown frame 'wam_hnd' (frames seen in /tf and /tf_static: schunk_hand, wam_hand, world)" \
  "$seqsync" import rosbag bags/demo_01.bag --map frame.json -o bad_out
edit_map joint.json "m['sources'][0] = {'features': ['wam.x', 'wam.y', 'wam.z'], 'topic': '/wam/joint_states', \
'type': 'sensor_msgs/JointState', 'joints': ['nope', 'nope2', 'nope3']}"
expect_error "demo_01.bag: /wam/joint_states: unknown joint 'nope' (joints seen: " \
  "$seqsync" import rosbag bags/demo_01.bag --map joint.json -o bad_out
edit_map type.json "m['sources'][2]['type'] = 'geometry_msgs/PointStamped'"
expect_error "demo_01.bag: /box/pose: messages of type geometry_msgs/PoseStamped, the map reads geometry_msgs/PointStamped" \
  "$seqsync" import rosbag bags/demo_01.bag --map type.json -o bad_out

# Malformed maps name the map and the field.
printf '{"format": "seqsync-topic-map", "version": 1,\n "task": ' > badjson.json
expect_error "badjson.json:2: " "$seqsync" import rosbag bags/demo_01.bag --map badjson.json -o bad_out
edit_map unknown.json "m['sources'][1]['frame'] = 'x'"
expect_error "unknown.json: sources[1].frame: unknown field" \
  "$seqsync" import rosbag bags/demo_01.bag --map unknown.json -o bad_out
edit_map version.json "m['version'] = 2"
expect_error "version.json: version" "$seqsync" import rosbag bags/demo_01.bag --map version.json -o bad_out
edit_map nosource.json "del m['sources'][3]"
expect_error "nosource.json: sources: feature 'wam.contact' has no source" \
  "$seqsync" import rosbag bags/demo_01.bag --map nosource.json -o bad_out
edit_map twosources.json "m['sources'].append({'features': ['wam.contact'], 'topic': '/c', 'type': 'std_msgs/Bool'})"
expect_error "twosources.json: sources[5].features[0]: feature 'wam.contact' already has a source (sources[3])" \
  "$seqsync" import rosbag bags/demo_01.bag --map twosources.json -o bad_out
edit_map badfeature.json "m['sources'][3]['features'] = ['wam.contct']"
expect_error "badfeature.json: sources[3].features[0]: unknown feature 'wam.contct' (not in task.features)" \
  "$seqsync" import rosbag bags/demo_01.bag --map badfeature.json -o bad_out
edit_map nolabels.json "del m['labels']"
expect_error "labels for flow(s) wam but not schunk" \
  "$seqsync" import rosbag bags/demo_01.bag --map nolabels.json --labels wam=/seqsync/wam/label -o bad_out

# Not a bag, and no python3-rosbag.
echo "not a bag" > text.bag
expect_error "text.bag: not a readable ROS bag" "$seqsync" import rosbag text.bag --map bags/map.json -o bad_out
printf '#!/bin/sh\nexec %s -S "$@"\n' "$python" > python_without_rosbag
chmod +x python_without_rosbag
expect_error "needs Debian's python3-rosbag" \
  "$seqsync" import rosbag bags/demo_01.bag --map bags/map.json -o bad_out --python "$tmp/python_without_rosbag"
SEQSYNC_PYTHON="$tmp/python_without_rosbag" expect_error "needs Debian's python3-rosbag" \
  "$seqsync" ros teach --scene box --demos 1 -o bad_out
echo "PASS"
