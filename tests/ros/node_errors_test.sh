#!/usr/bin/env bash
# The ROS nodes' errors: bad files are exit 2 naming the file and what is wrong, reported before
# any master is needed; no master is exit 1 naming ROS_MASTER_URI. Usage: node_errors_test.sh SEQSYNC
set -euo pipefail
seqsync="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# A port nobody listens on: nothing here may need a master, except the last case, which must fail.
port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$tmp/ros_home" ROS_LOG_DIR="$tmp/ros_log"
"$seqsync" generate --task box --demos 4 -o "$tmp/box" 2>/dev/null
"$seqsync" learn "$tmp/box" -o "$tmp/box.json" 2>/dev/null
"$seqsync" generate --task simple --demos 4 -o "$tmp/simple" 2>/dev/null
"$seqsync" learn "$tmp/simple" -o "$tmp/simple.json" 2>/dev/null
"$seqsync" ros teach --scene box --demos 1 -o "$tmp/bags" 2>/dev/null
printf '{"format": "seqsync-topic-map", ' >"$tmp/broken_map.json"

expect() {  # CODE PATTERN CMD...: exit code CODE and stderr containing PATTERN
  local code="$1" pattern="$2" rc=0
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
  if [[ $rc -ne $code ]] || ! grep -qF -- "$pattern" "$tmp/err"; then
    echo "FAIL: $* -> exit $rc (want $code), stderr:" >&2
    cat "$tmp/err" >&2
    exit 1
  fi
  echo "ok: exit $code: $(head -c 200 "$tmp/err")"
}
expect 2 "$tmp/broken_map.json" "$seqsync" ros executor "$tmp/box.json" --map "$tmp/broken_map.json"
expect 2 "$tmp/missing.json" "$seqsync" ros executor "$tmp/missing.json" --map "$tmp/bags/map.json"
expect 2 "$tmp/simple.json: the model does not fit the topic map's task" \
  "$seqsync" ros executor "$tmp/simple.json" --map "$tmp/bags/map.json"
expect 2 "--start" "$seqsync" ros executor "$tmp/box.json" --map "$tmp/bags/map.json" --start nosuch=1
expect 2 "nosuch" "$seqsync" ros sim --scene nosuch
expect 2 "$tmp/simple.json" "$seqsync" ros sim --scene box --model "$tmp/simple.json"
expect 2 "--rate" "$seqsync" ros sim --scene box --rate 0
# Valid files, no master: exit 1 naming the URI (after init_ros's 10 s).
expect 1 "no ROS master answers at $ROS_MASTER_URI" "$seqsync" ros executor "$tmp/box.json" --map "$tmp/bags/map.json"
# A ROS argument ROS refuses (a name starting with a digit): exit 2 naming it, before any master.
expect 2 "ROS arguments '1x:=/a'" "$seqsync" ros executor "$tmp/box.json" --map "$tmp/bags/map.json" 1x:=/a
# A private parameter is set on the master inside ros::init: without a master that wait is bounded
# too (exit 1 naming the URI, not a node that hangs).
expect 1 "no ROS master answers at $ROS_MASTER_URI" \
  "$seqsync" ros sim --scene box _wait:=5
