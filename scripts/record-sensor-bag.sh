#!/usr/bin/env bash
# Remakes tests/data/kitchen_sensors.bag (played by tests/sensor_bag.test): a short drive of the simulated robot
# in the kitchen, recorded with real `rosbag record` (bz2-compressed) from rgbd_sim's sensor topics
# (camera/depth_registered/points, camera/rgb/image_raw, camera/rgb/camera_info, scan, /tf, /tf_static). The robot
# starts at table_1_south facing table_1 (the cereal box on it), turns there to 30 degrees, drives to
# table_2_west, and looks at table_2 (the coke on it). To keep the bag small (< 2 MB) the camera is the Kinect decimated to 320x240 (its
# 58 x 45 degrees, every second row and column), readings beyond 1.2 m are left out (NaN), the colour image is
# noise-free (it compresses), and frames come at 0.25 Hz.
# Usage: scripts/record-sensor-bag.sh [OUT.bag] (after make build).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
out="$(realpath -m "${1:-tests/data/kitchen_sensors.bag}")"
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
mkdir -p "$ROS_HOME"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"
log="$ROS_HOME/record-sensor-bag.log"
: > "$log"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

roslaunch -p "$port" objsearch sim.launch x:=2.0 y:=1.6 yaw:=1.5708 >> "$log" 2>&1 &
pids+=($!)
until rostopic list 2>/dev/null | grep -q /base_pose_ground_truth; do sleep 0.5; done
rosrun objsearch rgbd_sim maps/kitchen.world.yaml _placements:="cereal:table_1 coke:table_2" _seed:=1 _rate:=0.25 \
  _width:=320 _height:=240 _max_depth:=1.2 _rgb_sigma:=0 >> "$log" 2>&1 &
pids+=($!)
timeout 60 rostopic echo -n 1 /camera/rgb/camera_info > /dev/null

rm -f "$out"
rosbag record --bz2 -O "$out" /camera/depth_registered/points /camera/rgb/image_raw /camera/rgb/camera_info \
  /scan /tf /tf_static >> "$log" 2>&1 &
record=$!
pids=("$record" "${pids[@]}")
# A frame at table_1_south facing table_1; the robot turns there to 30 degrees (frames that see only a corner of
# table_1, its centre about 60 degrees off the camera's axis, as when the robot leaves); then it drives to
# table_2_west and looks at table_2. Each goal goes through the move_base action topics and its result is
# awaited; 4.2 s at each stop give at least one frame at 0.25 Hz.
timeout 120 python3 - <<'PY'
import math
import time
import rospy
from move_base_msgs.msg import MoveBaseActionGoal, MoveBaseActionResult
rospy.init_node("record_sensor_bag_drive", anonymous=True)
results = []
rospy.Subscriber("/move_base/result", MoveBaseActionResult, results.append)
goals = rospy.Publisher("/move_base/goal", MoveBaseActionGoal, queue_size=1, latch=True)
time.sleep(4.2)
for i, (x, y, yaw) in enumerate([(2.0, 1.6, math.pi / 6), (3.5, 1.8, 0.0)]):
    goal = MoveBaseActionGoal()
    goal.goal_id.id = "record_sensor_bag_%d" % i
    goal.goal.target_pose.header.frame_id = "map"
    goal.goal.target_pose.pose.position.x, goal.goal.target_pose.pose.position.y = x, y
    goal.goal.target_pose.pose.orientation.z, goal.goal.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    goals.publish(goal)
    while not any(r.status.goal_id.id == goal.goal_id.id for r in results):
        if rospy.is_shutdown():
            raise SystemExit("record-sensor-bag: shut down before the goal's result")
        time.sleep(0.1)
    print("record-sensor-bag: at (%.2f, %.2f, yaw %.2f): status %d" % (x, y, yaw, results[-1].status.status))
    time.sleep(4.2)
PY
kill -INT "$record"
wait "$record" || true
# rosbag record's child writes OUT.bag.active and renames it when it has closed the bag.
for _ in $(seq 60); do [ -f "$out" ] && [ ! -f "$out.active" ] && break; sleep 1; done
rosbag info "$out"
