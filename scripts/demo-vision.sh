#!/usr/bin/env bash
# The vision half of `make demo`: paper A's Exp. A from pixels. Runs kitchen_search.launch perception:=vision
# twice on one knowledge base (run 2 continues run 1's posterior), each on a private master: rgbd_sim renders
# the kitchen from the robot's camera, object_recognition_3d finds the trained 3D models in its clouds, the
# semantic map and room_planner take its answers as the views' observations. Prints, per run, the viewpoints
# the planner went to with what the 3D detector saw, and the committed answers.
# Usage: demo-vision.sh [TRUTH] (default "cereal:table_1 coke:table_2").
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
mkdir -p "$ROS_HOME"
truth="${1:-cereal:table_1 coke:table_2}"
kb="$ROS_HOME/demo_vision_kb.pl"
rm -f "$kb"

for run in 1 2; do
  port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI="http://localhost:$port"
  log="$ROS_HOME/demo-vision-run$run.log"
  echo "demo: Exp. A run $run from pixels: roslaunch objsearch kitchen_search.launch perception:=vision truth:=\"$truth\" (log: $log)"
  roslaunch -p "$port" objsearch kitchen_search.launch perception:=vision truth:="$truth" kb:="$kb" > "$log" 2>&1 &
  launch_pid=$!
  for _ in $(seq 600); do
    grep -q "room_planner: committed after\|room_planner.*has died\|process has died" "$log" && break
    sleep 1
  done
  sleep 1
  kill -INT "$launch_pid" 2>/dev/null || true
  wait "$launch_pid" 2>/dev/null || true
  echo "demo: run $run: the viewpoints, what the 3D detector saw on the way (object_recognition_3d) and what the"
  echo "  semantic map recorded of it (a reading counts only for the place in the camera's view):"
  # One line per goal, then the 3D detector's answers while going there and looking, and the semantic map's
  # evidence or refusal for each (repeats counted).
  grep -ho "room_planner: goal .*\|object_recognition_3d: [0-9]* clusters.*\|semantic_map: from [a-z0-9_]* at [0-9]*: .*\|semantic_map: reading ignored: from [a-z0-9_]*: [a-z0-9_]* is not in the camera's view" "$log" \
    | sed -e 's/object_recognition_3d: .*; found \(.*\) ([0-9.]* s)$/3D detector: found \1/' -e 's/ at ([^)]*) in map//g' \
      -e 's/semantic_map: from \([a-z0-9_]*\) at [0-9]*: \(.*\)/semantic map: from \1: \2/' \
      -e 's/semantic_map: reading ignored: from \([a-z0-9_]*\): \([a-z0-9_]*\) is not.*/semantic map: ignored at \1 (\2 not in view)/' \
    | uniq -c | sed -e 's/^ *\([0-9]*\) \(room_planner.*\)/  \2/' -e 's/^ *\([0-9]*\) \(3D detector.*\)/    \2 (x\1 readings)/' \
      -e 's/^ *\([0-9]*\) \(semantic map.*\)/      \2 (x\1)/' || true
  grep -ho "room_planner: committed after.*" "$log" || { echo "demo: run $run did not commit (see $log)"; exit 1; }
done
steps() { grep -ho "committed after [0-9]* steps" "$ROS_HOME/demo-vision-run$1.log" | grep -o "[0-9]*" | head -1; }
echo "demo: Exp. A from pixels: run 1 took $(steps 1) steps, run 2 (from run 1's posterior) $(steps 2)"
