<!-- Paper B's multirobot search over ROS on the office floor: robots:=2 or 3 robots in namespaces /robot1, /robot2,
     /robot3 (each with its own base_sim, tf frames robotN/odom and robotN/base_link, detector and vs_planner;
     launch/team_robot.launch) on one master and one map, two targets, and team_relay forwarding each robot's
     TeamBelief to its teammates with communication success rate `csr` (seeded drops).
     host:=1 and host:=2 split a two-robot team over two machines on one master (tests/two_hosts.test): host 1
     (the master's) runs map_server, robot1 and team_relay, host 2 runs robot2, whose map and packets travel
     over the network.
     roslaunch objsearch team_search.launch [robots:=2] [csr:=0.5] [seed:=1] [speed:=2.0] [host:=all|1|2] [rviz:=true] -->
<launch>
  <arg name="robots" default="2" doc="2 or 3"/>
  <arg name="csr" default="0.5" doc="communication success rate of team_relay"/>
  <arg name="seed" default="1" doc="seed of the link and the detectors"/>
  <arg name="speed" default="2.0" doc="base_sim's top speed (m/s)"/>
  <arg name="look_period" default="1.0" doc="seconds between the simulated detector's readings while a robot stands"/>
  <arg name="camera_false_positive" default="" doc="the simulated detectors' false-positive rate if not config/vs_planner.yaml's (the planners keep the config's)"/>
  <arg name="targets" default="coke cereal" doc="target names"/>
  <arg name="truth" default="coke:40.5,13.0 cereal:12.0,4.5" doc="where the targets are: name:x,y ..."/>
  <arg name="rviz" default="false" doc="open rviz on the search (launch/team_search.rviz: the map, every robot, heat maps, plans, goals)"/>
  <arg name="host" default="all" doc="all (every node), 1 (map_server, robot1, team_relay) or 2 (robot2)"/>
  <arg name="config" value="$(find objsearch)/config/vs_planner.yaml"/>
  <arg name="first" value="$(eval host in ('all', 1, '1'))"/>
  <arg name="second" value="$(eval host in ('all', 2, '2'))"/>
  <node if="$(arg first)" pkg="objsearch" type="map_server" name="map_server" args="$(find objsearch)/maps/office_floor.yaml" required="true">
    <param name="layout" value="$(find objsearch)/maps/office_floor.layout.yaml"/>
  </node>
  <include if="$(arg first)" file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot1"/> <arg name="x" value="28.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="0"/> <arg name="seed" value="$(eval arg('seed') * 10 + 1)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
    <arg name="look_period" value="$(arg look_period)"/> <arg name="camera_false_positive" value="$(arg camera_false_positive)"/>
  </include>
  <include if="$(arg second)" file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot2"/> <arg name="x" value="16.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="1"/> <arg name="seed" value="$(eval arg('seed') * 10 + 2)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
    <arg name="look_period" value="$(arg look_period)"/> <arg name="camera_false_positive" value="$(arg camera_false_positive)"/>
  </include>
  <include if="$(eval robots == 3 and host == 'all')" file="$(find objsearch)/launch/team_robot.launch">
    <arg name="name" value="robot3"/> <arg name="x" value="22.0"/> <arg name="y" value="7.0"/>
    <arg name="preference" value="2"/> <arg name="seed" value="$(eval arg('seed') * 10 + 3)"/>
    <arg name="targets" value="$(arg targets)"/> <arg name="truth" value="$(arg truth)"/>
    <arg name="speed" value="$(arg speed)"/> <arg name="config" value="$(arg config)"/>
    <arg name="look_period" value="$(arg look_period)"/> <arg name="camera_false_positive" value="$(arg camera_false_positive)"/>
  </include>
  <node if="$(arg first)" pkg="objsearch" type="team_relay" name="team_relay" required="true" output="screen">
    <param name="robots" value="$(eval 'robot1 robot2 robot3' if robots == 3 else 'robot1 robot2')"/>
    <param name="csr" value="$(arg csr)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find objsearch)/launch/team_search.rviz"/>
</launch>
