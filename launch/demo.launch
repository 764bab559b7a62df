<!-- What `make demo` runs: the simulated robot on the kitchen map (sim.launch) and the semantic map
     (semantic_map.launch). roslaunch objsearch demo.launch [kb:=...] -->
<launch>
  <arg name="kb" default="semantic_map_kb.pl" doc="the semantic map's knowledge-base file"/>
  <include file="$(find objsearch)/launch/sim.launch"/>
  <include file="$(find objsearch)/launch/semantic_map.launch">
    <arg name="kb" value="$(arg kb)"/>
  </include>
</launch>
