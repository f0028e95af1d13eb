#!/usr/bin/env bash
# The launch example (examples/ros/closed_loop.launch, docs/ros.md) through roslaunch on a private
# rosmaster (scripts/ros_fixture.sh): one closed-loop trial of the box scene, the sim and the
# executor started by roslaunch through the example's wrapper, inside a group that remaps the box
# pose to /vrpn/box. The trial succeeds only when both nodes take the remapping (the executor would
# wait for a pose nobody publishes), and a probe on /vrpn/box must see the sim's pose there.
# Usage: launch_example_test.sh SEQSYNC SOURCE_DIR
set -euo pipefail
seqsync="$(realpath "$1")"  # roslaunch runs the nodes in ROS_HOME
src="$2"
source "$src/scripts/ros_fixture.sh"
work="$ROS_TMP"
"$seqsync" teach box --demos 6 --seed 1 -o "$work/set" 2>/dev/null
"$seqsync" learn "$work/set" -o "$work/model.json" 2>/dev/null
"$seqsync" ros teach --scene box --demos 1 -o "$work/bags" 2>/dev/null
cat >"$work/remapped.launch" <<LAUNCH
<launch>
  <group>
    <remap from="/box/pose" to="/vrpn/box"/>
    <include file="$src/examples/ros/closed_loop.launch">
      <arg name="model" value="$work/model.json"/>
      <arg name="map" value="$work/bags/map.json"/>
      <arg name="rate" value="3.0"/>
    </include>
  </group>
</launch>
LAUNCH
ros_fixture_start
export ROS_PACKAGE_PATH="$src/examples/ros${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}" SEQSYNC="$seqsync"
ros_bg probe rostopic echo -n 1 /vrpn/box
# roslaunch uses the fixture's master (it starts none while one answers) and ends when the
# required sim has decided the trial.
ros_bg launch timeout 150 roslaunch "$work/remapped.launch"
status=0
ros_wait launch || status=$?
log="$work/launch.log"
if ! grep -q "^outcome success" "$log"; then
  echo "launch_example_test: the trial did not succeed (roslaunch exit $status):" >&2
  tail -n 40 "$log" >&2
  exit 1
fi
for ((i = 0; i < 50; i++)); do
  kill -0 "${ROS_PIDS[probe]}" 2>/dev/null || break
  sleep 0.1
done
if ! grep -q "position" "$work/probe.log"; then
  echo "launch_example_test: no pose seen on /vrpn/box (the sim did not take the remapping)" >&2
  exit 1
fi
grep "^outcome" "$log"
echo "ok: the launch example's trial succeeded with the box pose on /vrpn/box"
