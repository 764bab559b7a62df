#!/usr/bin/env bash
# The ROS half of `make demo`: launches map.launch (map_server on the kitchen
# map) on a private master, prints what /map and /map_metadata hold as ROS tools see them, then shuts down.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"
map="${1:-$root/maps/kitchen.yaml}"

echo "demo: roslaunch objsearch map.launch map:=$map"
roslaunch -p "$port" objsearch map.launch map:="$map" > "$ROS_HOME/demo-roslaunch.log" 2>&1 &
launch_pid=$!
trap 'kill "$launch_pid" 2>/dev/null; wait "$launch_pid" 2>/dev/null || true' EXIT

for _ in $(seq 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
echo "demo: rostopic echo -n1 /map/header, /map_metadata:"
timeout 30 rostopic echo -n1 /map/header
timeout 30 rostopic echo -n1 /map_metadata
echo "demo: rostopic info /map:"
rostopic info /map
echo "demo: the same map offline (objsearch map info):"
target/release/objsearch map info "$map"
