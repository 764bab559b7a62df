#!/usr/bin/env bash
# Regenerates tests/data/camera_table_1.bag, the camera stream tests/object_detection_2d_bag.test plays into
# object_detection_2d: rgbd_sim (launch/rgbd_sim.launch, the world file's placements) at Table 1's south
# viewpoint, which sees the cereal box, recorded by scripts/record_camera_bag.py (two colour frames with their
# registered depth, camera_info and tf; depth as 16UC1 mm, bz2-compressed, under 2 MB). Needs `make build`.
#   scripts/record-camera-bag.sh [OUT.bag]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/tests/data/camera_table_1.bag}"
# shellcheck source=scripts/ros-env.sh
source "$root/scripts/ros-env.sh"
export ROS_HOME="${ROS_HOME:-$(mktemp -d)}"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
roslaunch -p "$port" objsearch rgbd_sim.launch x:=2.0 y:=1.6 yaw:=1.5708 rate:=2 > "$ROS_HOME/record.log" 2>&1 &
launch=$!
trap 'kill -INT $launch; wait $launch || true' EXIT
python3 "$root/scripts/record_camera_bag.py" "$out"
ls -l "$out"
