<!-- Paper A's semantic map: the knowledge base of MAP (a ProbLog program, default the kitchen), continued from
     KB when that file exists; takes objsearch_msgs/DetectionArray on detections, publishes object_beliefs and
     serves get_room_prior; belief_markers draws those beliefs for rviz on object_belief_markers.
     fresh:=true starts the knowledge base from MAP even when KB exists (the old file is kept as KB.old).
     Without kb:= the file is the node's default, prefixed by its namespace, so that namespaced maps keep apart.
     roslaunch objsearch semantic_map.launch [map:=...] [kb:=...] [fresh:=true] -->
<launch>
  <arg name="map" default="$(find objsearch)/maps/kitchen.pl" doc="semantic map (ProbLog program)"/>
  <arg name="kb" default="" doc="knowledge-base file, relative to $ROS_HOME; default semantic_map_kb.pl prefixed by the namespace (robot1_semantic_map_kb.pl in /robot1)"/>
  <arg name="fresh" default="false" doc="true: start KB from MAP, keeping the old file as KB.old"/>
  <arg name="seconds_per_unit" default="60" doc="seconds per unit of the knowledge base's clock"/>
  <node pkg="objsearch" type="semantic_map" name="semantic_map" args="$(arg map)" required="true" output="screen">
    <param name="kb" value="$(arg kb)"/>
    <param name="fresh" value="$(arg fresh)"/>
    <param name="seconds_per_unit" value="$(arg seconds_per_unit)"/>
  </node>
  <node pkg="objsearch" type="belief_markers" name="object_belief_markers">
    <remap from="beliefs" to="object_beliefs"/>
    <remap from="markers" to="object_belief_markers"/>
  </node>
</launch>
