<!-- Finds a model point cloud in a depth camera's point clouds and publishes objsearch_msgs/DetectionArray on
     detections (3D keypoint recognition through PCL, nodes/object_recognition_3d).
     roslaunch objsearch object_recognition_3d.launch model:=/path/to/milk.pcd [points:=/camera/depth_registered/points]
       [object_class:=milk] [instance_id:=milk_1] -->
<launch>
  <arg name="model" doc="the model's PCD file, in metres, in the camera's optical frame convention"/>
  <arg name="points" default="points" doc="sensor_msgs/PointCloud2 topic of the camera"/>
  <arg name="object_class" default="" doc="Detection.object_class (empty: the model file's stem)"/>
  <arg name="instance_id" default="" doc="Detection.instance_id; searched holds it (or the class when empty)"/>
  <node pkg="objsearch" type="object_recognition_3d" name="object_recognition_3d" required="true">
    <param name="model" value="$(arg model)"/>
    <param name="object_class" value="$(arg object_class)"/>
    <param name="instance_id" value="$(arg instance_id)"/>
    <remap from="points" to="$(arg points)"/>
  </node>
</launch>
