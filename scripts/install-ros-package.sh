#!/usr/bin/env bash
# Installs the ROS side of objsearch into the catkin-style workspace build/ws (run by `make build` after cargo):
#   build/ws/.catkin                            marks the workspace for roslib's catkin_find
#   build/ws/lib/objsearch/<node>               copies of the node binaries of nodes/* (from target/release)
#   build/ws/share/objsearch/                   package.xml and links to config/, launch/, maps/, models/, tests/
#   build/ws/share/objsearch_msgs/              package.xml and links to msg/, srv/ (for rosmsg, rossrv)
#   build/ws/lib/python3/dist-packages/objsearch_msgs/   genpy's Python classes (for rospy, rostopic echo)
# scripts/ros-env.sh puts it on ROS_PACKAGE_PATH, CMAKE_PREFIX_PATH and PYTHONPATH. The repo root is never on
# ROS_PACKAGE_PATH, so roslaunch and rosrun find exactly one copy of each binary (the one in lib/objsearch),
# not cargo's under target/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ws="$root/build/ws"
export PATH="/usr/bin:$PATH"

mkdir -p "$ws"
touch "$ws/.catkin"

# Node binaries: every [[bin]] of the crates under nodes/, as cargo metadata lists them.
rm -rf "$ws/lib/objsearch"
mkdir -p "$ws/lib/objsearch"
bins=$(cargo metadata --format-version 1 --no-deps --manifest-path "$root/Cargo.toml" | python3 -c '
import json, os, sys
meta = json.load(sys.stdin)
nodes = os.path.join(sys.argv[1], "nodes") + os.sep
for p in meta["packages"]:
    if p["manifest_path"].startswith(nodes):
        for t in p["targets"]:
            if "bin" in t["kind"]:
                print(t["name"])
' "$root")
for b in $bins; do
  src="$root/target/release/$b"
  [ -x "$src" ] || { echo "install-ros-package: $src is missing: run cargo build --release --workspace" >&2; exit 1; }
  install -m 755 "$src" "$ws/lib/objsearch/$b"
done

# The objsearch package: metadata and links to the folders roslaunch/rostest read.
rm -rf "$ws/share/objsearch"
mkdir -p "$ws/share/objsearch"
ln -s "$root/package.xml" "$ws/share/objsearch/package.xml"
for d in config launch maps models tests; do ln -s "$root/$d" "$ws/share/objsearch/$d"; done
# 3D models of the kitchen world's objects, rendered by objsearch train3d (for perception:=vision).
mkdir -p "$ws/share/objsearch/models3d"
"$root/target/release/objsearch-train3d" --world "$root/maps/kitchen.world.yaml" --class cereal=cereal_box \
  --class coke=sodacan --out "$ws/share/objsearch/models3d/kitchen.json"

# The message package, for rosmsg/rossrv and rospack.
rm -rf "$ws/share/objsearch_msgs"
mkdir -p "$ws/share/objsearch_msgs"
for f in package.xml msg srv; do ln -s "$root/msgs/objsearch_msgs/$f" "$ws/share/objsearch_msgs/$f"; done

# Python classes with genpy, against the Debian message packages.
py="$ws/lib/python3/dist-packages/objsearch_msgs"
rm -rf "$py"
mkdir -p "$py/msg" "$py/srv"
: > "$py/__init__.py"
includes=(-Iobjsearch_msgs:"$root/msgs/objsearch_msgs/msg")
for dep in "$root"/msgs/msg_path/*; do
  name=$(basename "$dep")
  [ "$name" = objsearch_msgs ] || includes+=("-I$name:$dep/msg")
done
msgs=("$root"/msgs/objsearch_msgs/msg/*.msg)
srvs=("$root"/msgs/objsearch_msgs/srv/*.srv)
python3 /usr/lib/genpy/genmsg_py.py -p objsearch_msgs "${includes[@]}" -o "$py/msg" "${msgs[@]}"
python3 /usr/lib/genpy/genmsg_py.py --initpy -p objsearch_msgs -o "$py/msg"
python3 /usr/lib/genpy/gensrv_py.py -p objsearch_msgs "${includes[@]}" -o "$py/srv" "${srvs[@]}"
python3 /usr/lib/genpy/gensrv_py.py --initpy -p objsearch_msgs -o "$py/srv"

echo "install-ros-package: $ws: nodes [$(echo $bins)], ${#msgs[@]} messages, ${#srvs[@]} services"
