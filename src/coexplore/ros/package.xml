<?xml version="1.0"?>
<package format="2">
  <name>coexplore</name>
  <version>0.1.0</version>
  <description>Collaborative human-robot exploration: coexplore_node (the exploration engine) and
    coexplore_sim_node (the simulator in the loop). Built with CMake (-DCOEXPLORE_ROS=ON), not catkin;
    this manifest lets roslaunch and rospack find the nodes, launch files and configs.</description>
  <maintainer email="coexplore@localhost">coexplore</maintainer>
  <license>see the repository</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag_storage</depend>
  <exec_depend>roslaunch</exec_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
