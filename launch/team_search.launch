<!-- Paper B's multirobot search over ROS on the office floor: robots:=2 or 3 robots in namespaces /robot1, /robot2,
     /robot3 (each with its own base_sim, tf frames robotN/odom and robotN/base_link, detector and vs_planner;
     launch/team_robot.launch) on one master and one map, two targets, and team_relay forwarding each robot's
     TeamBelief to its teammates with communication success rate `csr` (seeded drops).
     roslaunch objsearch team_search.launch [robots:=2] [csr:=0.5] [seed:=1] [speed:=2.0] -->
<launch>
  <arg name="robots" default="2" doc="2 or 3"/>
  <arg name="csr" default="0.5" doc="communication success rate of team_relay"/>
  <arg name="seed" default="1" doc="seed of the link and the detectors"/>
  <arg name="speed" default="2.0" doc="base_sim's top speed (m/s)"/>
  <arg name="targets" default="coke cereal" doc="target names"/>
  <arg name="truth" default="coke:40.5,13.0 cereal:12.0,4.5" doc="where the targets are: name:x,y ..."/>
  <arg name="config" value="$(find objsearch)/config/vs_planner.yaml"/>
  <node pkg="objsearch" type="map_server" name="map_server" args="$(find objsearch)/maps/office_floor.yaml" required="true">
    <param name="layout" value="$(find objsearch)/maps/office_floor.layout.yaml"/>
  </node>
  <include file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot1"/> <arg name="x" value="28.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="0"/> <arg name="seed" value="$(eval arg('seed') * 10 + 1)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
  </include>
  <include file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot2"/> <arg name="x" value="16.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="1"/> <arg name="seed" value="$(eval arg('seed') * 10 + 2)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
  </include>
  <include if="$(eval robots == 3)" file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot3"/> <arg name="x" value="22.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="2"/> <arg name="seed" value="$(eval arg('seed') * 10 + 3)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
  </include>
  <node pkg="objsearch" type="team_relay" name="team_relay" required="true" output="screen">
    <param name="robots" value="$(eval 'robot1 robot2 robot3' if robots == 3 else 'robot1 robot2')"/>
    <param name="csr" value="$(arg csr)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
