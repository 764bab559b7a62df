<?xml version="1.0"?>
<package format="2">
  <name>objsearch_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of objsearch: object detections, beliefs over object locations,
    multirobot team beliefs, and the semantic map's room prior.</description>
  <maintainer email="objsearch@example.org">objsearch developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
</package>
