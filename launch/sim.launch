<!-- The simulated robot on a map: map_server serves the map, base_sim stands in for the robot's base and
     move_base (the move_base action, odom, base_pose_ground_truth, /tf map -> odom -> base_link).
     map_topic:=revised_map has base_sim plan on the mapper's grid (launch/mapper.launch) instead of map_server's.
     roslaunch objsearch sim.launch [map:=...] [x:=1.05 y:=0.5 yaw:=1.5708] [map_topic:=map] -->
<launch>
  <arg name="map" default="$(find objsearch)/maps/kitchen.yaml" doc="map_server YAML file"/>
  <arg name="x" default="1.05" doc="start x in the map frame (m); the kitchen's entrance by default"/>
  <arg name="y" default="0.5" doc="start y in the map frame (m)"/>
  <arg name="yaw" default="1.5708" doc="start heading (rad)"/>
  <arg name="map_topic" default="map" doc="the map base_sim plans on"/>
  <include file="$(find objsearch)/launch/map.launch">
    <arg name="map" value="$(arg map)"/>
  </include>
  <node pkg="objsearch" type="base_sim" name="base_sim" required="true" output="screen">
    <remap from="map" to="$(arg map_topic)"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="yaw" value="$(arg yaw)"/>
  </node>
</launch>
