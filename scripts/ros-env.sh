# Source me (bash or zsh) after `make build` to use objsearch's ROS package:
#   source scripts/ros-env.sh && roslaunch objsearch map.launch
# Puts the workspace build/ws on ROS_PACKAGE_PATH (Debian's rospkg adds /usr/share itself), CMAKE_PREFIX_PATH
# (roslib finds node binaries in build/ws/lib/objsearch) and PYTHONPATH (genpy classes), puts /usr/bin first
# in PATH (Debian's python3 has rospy; a pyenv one does not) and defaults ROS_HOSTNAME to localhost.
if [ -n "${BASH_SOURCE[0]:-}" ]; then
  _objsearch_here="${BASH_SOURCE[0]}"
else
  _objsearch_here="${(%):-%x}"
fi
OBJSEARCH_WS="$(cd "$(dirname "$_objsearch_here")/.." && pwd)/build/ws"
export OBJSEARCH_WS
unset _objsearch_here

# Prepends $2 to the colon-separated variable named $1 unless it is already there.
_objsearch_prepend() {
  local current
  eval "current=\${$1:-}"
  case ":$current:" in
    *":$2:"*) ;;
    *) export "$1=$2${current:+:$current}" ;;
  esac
}
_objsearch_prepend ROS_PACKAGE_PATH "$OBJSEARCH_WS/share"
_objsearch_prepend CMAKE_PREFIX_PATH "$OBJSEARCH_WS"
_objsearch_prepend PYTHONPATH "$OBJSEARCH_WS/lib/python3/dist-packages"
export PATH="/usr/bin:$PATH"
unset -f _objsearch_prepend
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"

[ -d "$OBJSEARCH_WS/lib/objsearch" ] || echo "ros-env.sh: $OBJSEARCH_WS is not built yet: run make build" >&2
