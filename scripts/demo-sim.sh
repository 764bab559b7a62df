#!/usr/bin/env bash
# The ROS half of `make demo`: launches demo.launch (map_server on the kitchen map + base_sim at the entrance +
# semantic_map) on a private master, prints what /map holds as ROS tools see it, drives the simulated robot
# round the kitchen's waypoints through the move_base action (scripts/demo-tour.py, Python's actionlib client),
# plays a recorded camera bag into the semantic map and prints its beliefs, then shuts down.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"

kb="$ROS_HOME/demo_kb.pl"
rm -f "$kb"
echo "demo: roslaunch objsearch demo.launch kb:=$kb (log: $ROS_HOME/demo-roslaunch.log)"
roslaunch -p "$port" objsearch demo.launch kb:="$kb" > "$ROS_HOME/demo-roslaunch.log" 2>&1 &
launch_pid=$!
trap 'kill "$launch_pid" 2>/dev/null; wait "$launch_pid" 2>/dev/null || true' EXIT

for _ in $(seq 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
echo "demo: rostopic echo -n1 /map/info:"
timeout 30 rostopic echo -n1 /map/info
echo "demo: the robot tours the kitchen's waypoints (move_base goals to base_sim):"
python3 scripts/demo-tour.py maps/kitchen.layout.yaml
echo "demo: the semantic map's beliefs before and after a recorded camera bag (tests/data/kitchen_detections.bag):"
timeout 30 rostopic echo -n1 /object_beliefs/beliefs | grep -E "object:|probabilities|p_none"
rosbag play -q tests/data/kitchen_detections.bag
sleep 1
timeout 30 rostopic echo -n1 /object_beliefs/beliefs | grep -E "object:|probabilities|p_none"
echo "demo: the knowledge base it saved: $kb ($(grep -c '^evidence' "$kb") evidence lines)"
