#!/usr/bin/env bash
# The fixture of the ROS tests and of scripts/ros_closed_loop.sh (sourced): a private rosmaster on a free loopback port, and the processes
# a test starts in the background, all stopped by PID on exit (success, failure or signal), with
# a check that none of them survives. Nothing is written outside the test's temporary folder.
#
#   source scripts/ros_fixture.sh
#   ros_fixture_start            # sets ROS_MASTER_URI, ROS_IP, ROS_HOME, ROS_LOG_DIR; exports them
#   ros_bg NAME CMD ARGS...      # starts CMD in the background; its PID in ROS_PIDS[NAME], output in $ROS_TMP/NAME.log
#   ros_stop NAME                # stops that process (SIGINT, then SIGKILL after 5 s) and waits for it
#   (on exit: every process still running is stopped, the master last, and the folder removed)
#
# Uses Debian's rosmaster (ros-core) and /usr/bin/python3 for the port and readiness checks.

ROS_TMP="$(mktemp -d "${TMPDIR:-/tmp}/seqsync-ros.XXXXXX")"
declare -A ROS_PIDS=()
ROS_MASTER_PID=""

_ros_kill() {  # PID: SIGINT, up to 5 s, then SIGKILL; waits for it
  local pid="$1" i
  kill -0 "$pid" 2>/dev/null || { wait "$pid" 2>/dev/null || true; return 0; }
  kill -INT "$pid" 2>/dev/null || true
  for ((i = 0; i < 50; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null || true
}

ros_fixture_cleanup() {
  local status=$? name leaked=""
  for name in "${!ROS_PIDS[@]}"; do _ros_kill "${ROS_PIDS[$name]}"; done
  if [[ -n "$ROS_MASTER_PID" ]]; then _ros_kill "$ROS_MASTER_PID"; fi
  for name in "${!ROS_PIDS[@]}"; do
    kill -0 "${ROS_PIDS[$name]}" 2>/dev/null && leaked+=" $name(${ROS_PIDS[$name]})"
  done
  if [[ -n "$ROS_MASTER_PID" ]] && kill -0 "$ROS_MASTER_PID" 2>/dev/null; then leaked+=" rosmaster($ROS_MASTER_PID)"; fi
  if [[ -n "$leaked" ]]; then
    echo "FAIL: processes left running:$leaked" >&2
    status=1
  fi
  if [[ $status -ne 0 && -d "$ROS_TMP" ]]; then
    for f in "$ROS_TMP"/*.log; do [[ -f "$f" ]] && { echo "---- $(basename "$f")" >&2; tail -n 30 "$f" >&2; }; done
  fi
  rm -rf "$ROS_TMP"
  exit "$status"
}
trap ros_fixture_cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ros_fixture_start() {
  command -v rosmaster >/dev/null || { echo "FAIL: rosmaster is not installed (scripts/install_deps.sh installs ros-core)" >&2; exit 1; }
  local port i
  port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
  export ROS_MASTER_URI="http://127.0.0.1:$port"
  export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
  export ROS_HOME="$ROS_TMP/ros_home" ROS_LOG_DIR="$ROS_TMP/ros_log"
  mkdir -p "$ROS_HOME" "$ROS_LOG_DIR"
  rosmaster --core -p "$port" >"$ROS_TMP/rosmaster.log" 2>&1 &
  ROS_MASTER_PID=$!
  for ((i = 0; i < 100; i++)); do
    if /usr/bin/python3 -c "import sys, xmlrpc.client; sys.exit(xmlrpc.client.ServerProxy('$ROS_MASTER_URI').getPid('/fixture')[0] != 1)" 2>/dev/null; then
      return 0
    fi
    kill -0 "$ROS_MASTER_PID" 2>/dev/null || { echo "FAIL: rosmaster exited (port $port)" >&2; exit 1; }
    sleep 0.1
  done
  echo "FAIL: rosmaster did not answer on $ROS_MASTER_URI within 10 s" >&2
  exit 1
}

ros_bg() {
  local name="$1"
  shift
  "$@" >"$ROS_TMP/$name.log" 2>&1 &
  ROS_PIDS[$name]=$!
}

ros_stop() {
  _ros_kill "${ROS_PIDS[$1]}"
  unset "ROS_PIDS[$1]"
}

ros_wait() {  # NAME: waits for the process to exit by itself; returns its exit code
  local rc=0
  wait "${ROS_PIDS[$1]}" || rc=$?
  unset "ROS_PIDS[$1]"
  return $rc
}
