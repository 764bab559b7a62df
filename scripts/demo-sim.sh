#!/usr/bin/env bash
# The ROS half of `make demo`: launches kitchen_search.launch on a private master (the simulated robot and
# detector in the kitchen, the semantic map and the room's POMDP-IR controller), shows /map as ROS tools see
# it, waits for the controller's committed answers, prints them with the semantic map's beliefs, then shuts
# down. Usage: demo-sim.sh [TRUTH] (default "cereal:table_1 coke:table_2").
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"
truth="${1:-cereal:table_1 coke:table_2}"

kb="$ROS_HOME/demo_kb.pl"
rm -f "$kb"
echo "demo: roslaunch objsearch kitchen_search.launch truth:=\"$truth\" (log: $ROS_HOME/demo-roslaunch.log)"
roslaunch -p "$port" objsearch kitchen_search.launch truth:="$truth" kb:="$kb" > "$ROS_HOME/demo-roslaunch.log" 2>&1 &
launch_pid=$!
trap 'kill "$launch_pid" 2>/dev/null; wait "$launch_pid" 2>/dev/null || true' EXIT

for _ in $(seq 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
echo "demo: rostopic echo -n1 /map/info:"
timeout 30 rostopic echo -n1 /map/info
echo "demo: the robot searches the kitchen (room_planner -> move_base -> base_sim; camera_sim -> detections):"
timeout 240 rostopic echo -n1 /planner_beliefs | grep -E "source|step|object:|locations|probabilities|p_none|committed"
grep -ho "room_planner: committed after.*" "$ROS_HOME/demo-roslaunch.log" || true
echo "demo: the semantic map's beliefs after the search (knowledge base $kb):"
timeout 30 rostopic echo -n1 /object_beliefs/beliefs | grep -E "object:|probabilities|p_none"
