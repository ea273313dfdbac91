<!-- coexplore_node on a robot: the human's and the robot's depth cameras
     (human/depth, robot/depth with camera_info), robot/odometry, and tf2 from
     `world_frame` to each image's frame. -->
<launch>
  <arg name="config" doc="the YAML config file (grid, robot, human, objective, planning, replay), as coexplore replay takes"/>
  <arg name="objective" default="" doc="csqmi, roi_csqmi or oavi (default: the config's replay.objective, else oavi)"/>
  <arg name="world_frame" default="map"/>
  <arg name="depth_scale" default="0.001" doc="metres per unit of a 16UC1 depth image"/>
  <arg name="tf_timeout" default="0.5" doc="wall seconds a frame waits for its transform before it is dropped"/>
  <arg name="map_wait" default="1.0" doc="wall seconds without a robot frame after which a due plan is made on the map as it is"/>
  <arg name="output_dir" default="coexplore_map" doc="where save_map writes map.bt, cells.ply and stats.json (relative: to ROS_HOME, roslaunch's working folder)"/>
  <arg name="idle_warning" default="10" doc="wall seconds without a plan after which the node says what it waits for (0: never)"/>
  <arg name="ns" default="coexplore"/>
  <group ns="$(arg ns)">
    <node pkg="coexplore" type="coexplore_node" name="coexplore_node" output="screen">
      <param name="config" type="str" value="$(arg config)"/>
      <param if="$(eval objective != '')" name="objective" type="str" value="$(arg objective)"/>
      <param name="world_frame" type="str" value="$(arg world_frame)"/>
      <param name="depth_scale" type="double" value="$(arg depth_scale)"/>
      <param name="tf_timeout" type="double" value="$(arg tf_timeout)"/>
      <param name="map_wait" type="double" value="$(arg map_wait)"/>
      <param name="output_dir" type="str" value="$(arg output_dir)"/>
      <param name="idle_warning" type="double" value="$(arg idle_warning)"/>
    </node>
  </group>
</launch>
