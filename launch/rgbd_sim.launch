<!-- The simulated robot with its RGB-D camera and laser: map_server + base_sim (launch/sim.launch) + rgbd_sim
     rendering the world file's 3D scene from the robot's pose (camera/rgb/image_raw, camera/depth/image_raw,
     camera/rgb/camera_info, camera/depth_registered/points, scan; /tf_static base_link -> camera_link ->
     camera_rgb_optical_frame and base_laser_link; services move_object, set_door).
     roslaunch objsearch rgbd_sim.launch [world:=...] [placements:="cereal:table_2 coke:table_1"] [seed:=0]
       [rate:=10] [x:=2.0 y:=1.6 yaw:=1.5708] -->
<launch>
  <arg name="map" default="$(find objsearch)/maps/kitchen.yaml" doc="map_server YAML file"/>
  <arg name="world" default="$(find objsearch)/maps/kitchen.world.yaml" doc="rgbd_sim world file (same layout as the map)"/>
  <arg name="placements" default="" doc="objects moved at start, object:furniture ...; empty = the world file's"/>
  <arg name="seed" default="0" doc="seed of the sensor noise"/>
  <arg name="rate" default="10" doc="frames per second (Hz)"/>
  <arg name="x" default="1.05" doc="start x in the map frame (m); the kitchen's entrance by default"/>
  <arg name="y" default="0.5" doc="start y in the map frame (m)"/>
  <arg name="yaw" default="1.5708" doc="start heading (rad)"/>
  <include file="$(find objsearch)/launch/sim.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="yaw" value="$(arg yaw)"/>
  </include>
  <node pkg="objsearch" type="rgbd_sim" name="rgbd_sim" args="$(arg world)" required="true">
    <param name="placements" value="$(arg placements)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate" value="$(arg rate)"/>
  </node>
</launch>
