<!-- Records tests/data/kitchen_drive.bag (run by scripts/record-kitchen-drive.sh): the simulated kitchen
     (launch/rgbd_sim.launch: map_server, base_sim at 1 m/s, rgbd_sim at 5 Hz with a 64 x 48 camera) driven by
     kitchen_drive.py through the viewpoints of the mapper's rostest, which also thins the clouds to one a second
     with x, y, z only; rosbag records the laser scans, the thinned clouds and /tf, /tf_static. The launch ends
     when the drive does (kitchen_drive.py is required). -->
<launch>
  <arg name="bag" doc="the bag file to write"/>
  <group>
    <remap from="camera/depth_registered/points" to="camera/depth_registered/points_all"/>
    <include file="$(find objsearch)/launch/rgbd_sim.launch">
      <arg name="rate" value="5"/>
    </include>
  </group>
  <param name="rgbd_sim/width" value="64"/>
  <param name="rgbd_sim/height" value="48"/>
  <param name="base_sim/max_linear" value="1.0"/>
  <param name="base_sim/max_angular" value="2.0"/>
  <node pkg="rosbag" type="record" name="record"
        args="--bz2 -O $(arg bag) /scan /camera/depth_registered/points /tf /tf_static"/>
  <node pkg="objsearch" type="kitchen_drive.py" name="kitchen_drive" required="true" output="screen"/>
</launch>
