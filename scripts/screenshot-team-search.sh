#!/usr/bin/env bash
# Makes docs/team_search.png: runs `roslaunch objsearch team_search.launch rviz:=true` on a virtual X display
# (Xvfb, through xvfb-run), waits until both robots have planned (their heat maps, plans and goals are out),
# then grabs the whole screen with ImageMagick's `import -window root` (or xwd + convert) and stops the launch.
#   scripts/screenshot-team-search.sh [OUT.png] [SECONDS]   (after make build; default docs/team_search.png, 25 s)
# Needs xvfb-run (Debian xvfb), rviz (ros-rviz) and import (imagemagick) or xwd (x11-apps) + convert.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/docs/team_search.png}"
wait_s="${2:-25}"
missing=()
for tool in xvfb-run rviz; do command -v "$tool" >/dev/null || [ -x "/usr/bin/$tool" ] || missing+=("$tool"); done
if ! command -v import >/dev/null && ! { command -v xwd >/dev/null && command -v convert >/dev/null; }; then
  missing+=("import (imagemagick) or xwd + convert")
fi
if [ "${#missing[@]}" -gt 0 ]; then
  echo "screenshot-team-search: missing: ${missing[*]} (apt-get install xvfb rviz imagemagick x11-apps)" >&2
  exit 1
fi
export PATH="/usr/bin:$PATH"
# shellcheck source=scripts/ros-env.sh
source "$root/scripts/ros-env.sh"
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
grab='if command -v import >/dev/null; then import -window root "$0"; else xwd -root -silent | convert xwd:- "$0"; fi'
xvfb-run -a -s "-screen 0 1700x640x24" bash -c '
  roscore -p "$1" >/dev/null 2>&1 & core=$!
  sleep 3
  roslaunch objsearch team_search.launch rviz:=true >"$ROS_HOME/screenshot-team-search.log" 2>&1 & launch=$!
  sleep "$2"
  bash -c "$3" "$4"
  kill -INT "$launch"; wait "$launch" || true
  kill -INT "$core"; wait "$core" || true
' _ "$port" "$wait_s" "$grab" "$out"
[ -s "$out" ] || { echo "screenshot-team-search: no picture written to $out" >&2; exit 1; }
echo "screenshot-team-search: wrote $out"
