#!/usr/bin/env bash
# Installs every Debian package that objsearch's build, demo and tests need. Idempotent: when everything is
# present it only checks (a second or so) and prints nothing but a summary line.
set -euo pipefail

packages=(
  # ROS 1 (Debian's ros_comm 1.15) and the standard message packages.
  python3-rosmaster python3-roslaunch python3-rosbag python3-rostopic python3-rosnode python3-rostest
  python3-rosunit python3-rosservice python3-rosparam python3-rosmsg python3-rospy python3-roslib rosbash rosout
  rospack-tools
  ros-std-msgs ros-geometry-msgs ros-sensor-msgs ros-nav-msgs ros-visualization-msgs ros-actionlib-msgs
  ros-move-base-msgs ros-tf2-msgs ros-pcl-msgs python3-genpy python3-genmsg
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs python3-visualization-msgs
  python3-actionlib-msgs python3-move-base-msgs python3-tf2-msgs python3-actionlib
  # Native libraries behind the FFI crates and the opencv crate.
  libpcl-dev libopencv-dev libopencv-contrib-dev liboctomap-dev clang libclang-dev pkg-config
  # Test data (box.png, graf1.png, ...) and the Python venv for the ProbLog oracle.
  opencv-doc python3-venv
  # The font `objsearch bench pomdp --png` draws its text with.
  fonts-dejavu-core
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
