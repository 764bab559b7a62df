<!-- Paper B's grid search over ROS on the department floor (maps/office_floor.*, Fig. 8): one simulated robot
     (map_server with the floor's layout, base_sim standing in for the base and move_base), the simulated
     detector grid_camera_sim (Eq. 3 from where the target really is, reported by range and bearing) and
     vs_planner (beliefs over 1 m cells, the convolutional policy with motion costs and hot spots, goals through
     goal dispatch). A door closes mid-run: `close_after` s after the launch a timed service call asks
     map_server's set_door to close door `close_door`; map_server publishes the map with the door drawn shut and
     base_sim, the detector and the planner all take it (the planner replans; a goal base_sim can no longer
     reach ends not-arrived and is replanned). close_door:=none keeps every door open.
     The conference room has two doors: with every door open the robot enters it through the east door, next to
     the target (measured: found in 43 s, 31 m); with the east door closing 8 s after the launch it goes round
     through the west door. base_sim drives at `speed` m/s (the real robot's 0.5 m/s makes a test slow).
     rviz:=true shows the map, the robot, the target's heat map, the hot-spot plan and the goal
     (launch/office_search.rviz; the heat-map display follows the target named coke). map_topic:=revised_map
     has base_sim and vs_planner plan on the mapper's grid (tests/mapper_reroute.test adds rgbd_sim and the
     mapper) instead of map_server's; the detector always sees map_server's.
     roslaunch objsearch office_search.launch [target:=coke] [x:=40.5 y:=13.0] [start_x:=28.0 start_y:=7.0]
       [close_door:=conference_room_door_2] [close_after:=8] [seed:=1] [speed:=2.0] [rviz:=true] [map_topic:=map] -->
<launch>
  <arg name="target" default="coke" doc="the target's name"/>
  <arg name="x" default="40.5" doc="where the target is: x in the map frame (m)"/>
  <arg name="y" default="13.0" doc="where the target is: y in the map frame (m)"/>
  <arg name="start_x" default="28.0" doc="the robot's start x (m): in the corridor, west of the conference room"/>
  <arg name="start_y" default="7.0" doc="the robot's start y (m)"/>
  <arg name="start_yaw" default="0.0" doc="the robot's start heading (rad)"/>
  <arg name="close_door" default="conference_room_door_2" doc="the door that closes mid-run (a door of maps/office_floor.layout.yaml), or none"/>
  <arg name="close_after" default="8" doc="seconds after the launch when the door closes"/>
  <arg name="seed" default="1" doc="seed of the simulated detector's noise"/>
  <arg name="speed" default="2.0" doc="base_sim's top speed (m/s)"/>
  <arg name="rviz" default="false" doc="open rviz on the search"/>
  <arg name="map_topic" default="map" doc="the map base_sim and vs_planner plan on"/>
  <arg name="config" value="$(find objsearch)/config/vs_planner.yaml"/>

  <node pkg="objsearch" type="map_server" name="map_server" args="$(find objsearch)/maps/office_floor.yaml" required="true">
    <param name="layout" value="$(find objsearch)/maps/office_floor.layout.yaml"/>
  </node>
  <node pkg="objsearch" type="base_sim" name="base_sim" required="true" output="screen">
    <remap from="map" to="$(arg map_topic)"/>
    <param name="x" value="$(arg start_x)"/>
    <param name="y" value="$(arg start_y)"/>
    <param name="yaw" value="$(arg start_yaw)"/>
    <param name="max_linear" value="$(arg speed)"/>
    <param name="max_angular" value="3.0"/>
  </node>
  <node pkg="objsearch" type="grid_camera_sim" name="grid_camera_sim" required="true" output="screen">
    <rosparam file="$(arg config)" command="load"/>
    <param name="targets" value="$(arg target):$(arg x),$(arg y)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <node pkg="objsearch" type="vs_planner" name="vs_planner" required="true" output="screen">
    <remap from="map" to="$(arg map_topic)"/>
    <rosparam file="$(arg config)" command="load"/>
    <param name="baseline" value="$(find objsearch)/config/baseline-7x7.json"/>
    <param name="targets" value="$(arg target)"/>
    <param name="robot_id" value="robot1"/>
  </node>
  <node unless="$(eval close_door == 'none')" pkg="rosservice" type="rosservice" name="close_door" output="screen"
        args="call --wait set_door '{door: $(arg close_door), open: false}'"
        launch-prefix="bash -c 'sleep $(arg close_after); exec &quot;$0&quot; &quot;$@&quot;'"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find objsearch)/launch/office_search.rviz"/>
</launch>
