<!-- object_detection_2d (paper B's vs_vision): the simulator's objects (models/cereal, models/coke) searched in
     the RGB-D camera's colour frames, located with its registered depth, published on `detections`.
     Include it beside rgbd_sim (launch/rgbd_sim.launch) or a real camera with the same topics. -->
<launch>
  <arg name="models" default="$(find objsearch)/models/cereal $(find objsearch)/models/coke"/>
  <node pkg="objsearch" type="object_detection_2d" name="object_detection_2d" output="screen">
    <param name="models" value="$(arg models)"/>
    <param name="config" value="$(find objsearch)/config/object_detection_2d.yaml"/>
  </node>
</launch>
