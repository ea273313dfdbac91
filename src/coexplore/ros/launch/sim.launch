<!-- The simulator in the loop: coexplore_sim_node renders a world and flies
     coexplore_node's plans on simulated time, in lockstep. The run ends after
     `duration` simulated seconds (the simulator is required: roslaunch stops
     with it). -->
<launch>
  <arg name="world" default="two_walls" doc="a built-in world or a world YAML"/>
  <arg name="objective" default="oavi"/>
  <arg name="seed" default="0"/>
  <arg name="duration" default="30"/>
  <arg name="config" default="$(find coexplore)/config/sim.yaml"/>
  <arg name="output_dir" default="coexplore_sim" doc="the run (timeseries.csv, trajectory.ply, summary.json) and the saved map"/>
  <arg name="rviz" default="false"/>
  <arg name="ns" default="coexplore"/>
  <param name="/use_sim_time" value="true"/>
  <include file="$(find coexplore)/launch/coexplore.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="objective" value="$(arg objective)"/>
    <arg name="output_dir" value="$(arg output_dir)/map"/>
    <arg name="ns" value="$(arg ns)"/>
    <!-- The simulator never stops its camera: wait for every frame and pose,
         whatever the machine's load, so that the run stays in lockstep. -->
    <arg name="map_wait" value="30"/>
    <arg name="tf_timeout" value="10"/>
  </include>
  <group ns="$(arg ns)">
    <node pkg="coexplore" type="coexplore_sim_node" name="coexplore_sim_node" output="screen" required="true">
      <param name="world" type="str" value="$(arg world)"/>
      <param name="config" type="str" value="$(arg config)"/>
      <param name="objective" type="str" value="$(arg objective)"/>
      <param name="seed" type="int" value="$(arg seed)"/>
      <param name="duration" type="double" value="$(arg duration)"/>
      <param name="output_dir" type="str" value="$(arg output_dir)"/>
    </node>
  </group>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find coexplore)/rviz/coexplore.rviz"/>
</launch>
