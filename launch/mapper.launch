<!-- The mapper (nodes/mapper): integrates camera/depth_registered/points and scan at their tf poses into an
     OctoMap octree and publishes the revised occupancy grid (the static map from map_server's static_map with
     what the sensors saw over it) on `revised_map`, the projection alone on `projected_map`, the occupied
     voxels on `occupied_voxels`; serves save_octomap; saves the tree on shutdown.
     roslaunch objsearch mapper.launch [config:=...] [file:=mapper.ot] [output_map:=revised_map] -->
<launch>
  <arg name="config" default="$(find objsearch)/config/mapper.yaml" doc="parameter file"/>
  <arg name="file" default="mapper.ot" doc="the tree's file (.ot or .bt; relative to ROS_HOME)"/>
  <arg name="output_map" default="revised_map" doc="topic of the revised grid"/>
  <node pkg="objsearch" type="mapper" name="mapper" output="screen">
    <rosparam file="$(arg config)" command="load"/>
    <param name="file" value="$(arg file)"/>
    <remap from="revised_map" to="$(arg output_map)"/>
  </node>
</launch>
