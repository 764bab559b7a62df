<!-- Paper A's search loop over ROS in the simulated kitchen (the main job of `make demo`): the simulated robot
     (map_server + base_sim), its simulated detector (camera_sim, ground truth `truth`), the semantic map and the
     room's POMDP-IR controller (room_planner), which drives the robot through move_base until it commits.
     The planner's beliefs are drawn for rviz on planner_belief_markers, the map's on object_belief_markers;
     rviz:=true opens rviz with launch/objsearch.rviz (rviz is not installed by `make`: apt install rviz).
     The knowledge base KB (relative: in $ROS_HOME) is continued when it exists: the semantic map says at start
     which file it continues and how many observations it holds, and the planner starts from its posterior.
     A run with another truth needs fresh:=true (the old file is kept as KB.old) or another kb:=FILE.
     Every node's result lines go to the terminal (output="screen"); Ctrl-C ends every node within 2 s.
     perception:=oracle (default): camera_sim draws each view's detector outcome from the ground truth.
     perception:=vision: the loop from pixels: rgbd_sim renders the kitchen's 3D world (the objects placed as
     `truth` says) from the robot's camera, object_recognition_3d finds the models of objsearch train3d in its
     point clouds (sensor pose from tf), object_detection_2d (paper B's BRIEF + colour detector) finds them in its
     colour frames, and both detectors' answers are the views' observations.
     roslaunch objsearch kitchen_search.launch [truth:="cereal:table_1 coke:table_2"] [seed:=1] [kb:=FILE]
       [fresh:=true] [rviz:=true] [perception:=oracle|vision] -->
<launch>
  <arg name="truth" default="cereal:table_1 coke:table_2" doc="where the objects really are (object:place ...)"/>
  <arg name="seed" default="1" doc="seed of the simulated detector's noise and of the occlusions"/>
  <arg name="kb" default="" doc="the semantic map's knowledge base (continued when it exists; relative: in $ROS_HOME); default semantic_map_kb.pl prefixed by the namespace"/>
  <arg name="fresh" default="false" doc="true: start the knowledge base from the map, keeping the old file as KB.old"/>
  <arg name="rviz" default="false" doc="open rviz on the search"/>
  <arg name="perception" default="oracle" doc="oracle: camera_sim from the ground truth; vision: rgbd_sim and the detectors"/>
  <arg name="map" value="$(find objsearch)/maps/kitchen.pl"/>
  <include file="$(find objsearch)/launch/sim.launch"/>
  <include file="$(find objsearch)/launch/semantic_map.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="kb" value="$(arg kb)"/>
    <arg name="fresh" value="$(arg fresh)"/>
  </include>
  <node if="$(eval perception == 'oracle')" pkg="objsearch" type="camera_sim" name="camera_sim" args="$(arg map)"
        required="true" output="screen">
    <param name="truth" value="$(arg truth)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <group if="$(eval perception == 'vision')">
    <!-- The objects stand on the furniture `truth` names (its places are the kitchen's furniture). -->
    <node pkg="objsearch" type="rgbd_sim" name="rgbd_sim" args="$(find objsearch)/maps/kitchen.world.yaml" required="true">
      <param name="placements" value="$(arg truth)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="rate" value="2"/>
    </node>
    <!-- 3D recognition: the models objsearch train3d rendered of the world's objects (make build). -->
    <node pkg="objsearch" type="object_recognition_3d" name="object_recognition_3d" required="true" output="screen">
      <param name="models" value="$(find objsearch)/models3d/kitchen.json"/>
      <remap from="points" to="camera/depth_registered/points"/>
    </node>
    <!-- Paper B's vs_vision beside it: object_detection_2d finds the same objects in rgbd_sim's colour frames
         (camera/rgb/image_raw, located with camera/depth/image_raw); its answers reach semantic_map on
         `detections` too. -->
    <include file="$(find objsearch)/launch/object_detection_2d.launch"/>
  </group>
  <node pkg="objsearch" type="room_planner" name="room_planner" args="$(arg map)" output="screen">
    <param name="room" value="kitchen"/>
    <param name="kb" value="$(arg kb)"/>
    <!-- 3D recognition of a 640x480 cloud takes 1-2 s on an idle core and over 10 s on a loaded one; a view may
         wait for the frame after the one in progress at arrival. -->
    <param if="$(eval perception == 'vision')" name="view_timeout" value="60"/>
  </node>
  <node pkg="objsearch" type="belief_markers" name="planner_belief_markers">
    <remap from="beliefs" to="planner_beliefs"/>
    <remap from="markers" to="planner_belief_markers"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find objsearch)/launch/objsearch.rviz"/>
</launch>
