<!-- Serves a map_server map on /map (latched nav_msgs/OccupancyGrid), /map_metadata and the static_map service.
     roslaunch objsearch map.launch [map:=/path/to/map.yaml] [frame_id:=map] -->
<launch>
  <arg name="map" default="$(find objsearch)/maps/kitchen.yaml" doc="map_server YAML file to serve"/>
  <arg name="frame_id" default="map" doc="frame_id of the published map"/>
  <node pkg="objsearch" type="map_server" name="map_server" args="$(arg map)" required="true">
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>
