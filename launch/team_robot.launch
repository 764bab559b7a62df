<!-- One robot of a team (included by team_search.launch in the robot's namespace): base_sim with tf frames
     prefixed by the robot's name (map -> NAME/odom -> NAME/base_link), grid_camera_sim and vs_planner; the map
     is the team's /map. -->
<launch>
  <arg name="name" doc="the robot's name and namespace, e.g. robot1"/>
  <arg name="x" doc="start x (m)"/>
  <arg name="y" doc="start y (m)"/>
  <arg name="preference" doc="the robot's index in the team (tie-break of target choice)"/>
  <arg name="targets" doc="target names, space-separated"/>
  <arg name="truth" doc="where the targets are: name:x,y ..."/>
  <arg name="seed" doc="seed of the robot's simulated detector"/>
  <arg name="speed" doc="base_sim's top speed (m/s)"/>
  <arg name="config" doc="vs_planner's parameter file"/>
  <arg name="look_period" default="1.0" doc="seconds between grid_camera_sim's readings while the robot stands"/>
  <arg name="camera_false_positive" default="" doc="the simulated detector's false-positive rate if not the config's (vs_planner keeps the config's)"/>
  <group ns="$(arg name)">
    <remap from="map" to="/map"/>
    <node pkg="objsearch" type="base_sim" name="base_sim" required="true">
      <param name="x" value="$(arg x)"/>
      <param name="y" value="$(arg y)"/>
      <param name="max_linear" value="$(arg speed)"/>
      <param name="max_angular" value="3.0"/>
      <param name="odom_frame" value="$(arg name)/odom"/>
      <param name="base_frame" value="$(arg name)/base_link"/>
    </node>
    <node pkg="objsearch" type="grid_camera_sim" name="grid_camera_sim" required="true">
      <rosparam file="$(arg config)" command="load"/>
      <param name="targets" value="$(arg truth)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="frame_id" value="$(arg name)/base_link"/>
      <param name="look_period" value="$(arg look_period)"/>
      <param if="$(eval camera_false_positive != '')" name="false_positive" value="$(arg camera_false_positive)"/>
    </node>
    <node pkg="objsearch" type="vs_planner" name="vs_planner" required="true" output="screen">
      <rosparam file="$(arg config)" command="load"/>
      <param name="baseline" value="$(find objsearch)/config/baseline-7x7.json"/>
      <param name="targets" value="$(arg targets)"/>
      <param name="robot_id" value="$(arg name)"/>
      <param name="preference" value="$(arg preference)"/>
    </node>
  </group>
</launch>
