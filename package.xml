<?xml version="1.0"?>
<!-- The objsearch ROS package: launch files, maps, rostests and the node binaries built from nodes/.
     `make build` installs it into the catkin-style workspace build/ws (binaries in build/ws/lib/objsearch,
     this file and links to launch/, maps/, tests/ in build/ws/share/objsearch); source scripts/ros-env.sh to
     use it. Do not put this folder itself on ROS_PACKAGE_PATH: roslaunch would also find cargo's copies of
     the binaries under target/. -->
<package format="2">
  <name>objsearch</name>
  <version>0.1.0</version>
  <description>Object search for mobile robots: semantic map, per-room POMDP-IR planning, grid visual search,
    multirobot belief sharing and perception, as ROS 1 nodes written in Rust (rosrust).</description>
  <maintainer email="objsearch@example.org">objsearch developers</maintainer>
  <license>BSD-3-Clause</license>

  <exec_depend>objsearch_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rostest</exec_depend>
</package>
