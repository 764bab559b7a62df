#!/usr/bin/env bash
# Regenerates tests/data/kitchen_drive.bag, the recorded drive through the simulated kitchen that
# tests/mapper_bag.test plays into the mapper: runs tests/data/kitchen_drive.launch (rgbd_sim, base_sim, the drive
# and rosbag record) on its own master and prints rosbag info of the result. Needs `make build`.
#   scripts/record-kitchen-drive.sh [OUT.bag]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$(realpath -m "${1:-$root/tests/data/kitchen_drive.bag}")"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export PATH="/usr/bin:$PATH"
export ROS_HOSTNAME=localhost
ROS_HOME="$(mktemp -d)"
export ROS_HOME
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
roslaunch -p "$port" tests/data/kitchen_drive.launch bag:="$out" 2>&1 | grep -v "^\s*$" || true
test -f "$out" || { echo "record-kitchen-drive: no bag written (see $ROS_HOME/log)" >&2; exit 1; }
rosbag info "$out"
