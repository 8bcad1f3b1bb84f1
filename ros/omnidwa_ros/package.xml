<?xml version="1.0"?>
<package format="2">
  <name>omnidwa_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 nodes of omnidwa: the 6D-DWA local planner for omnidirectional multirotors
    (omnidwa_planner) and its simulator (omnidwa_sim). Built by omnidwa's CMake with
    -DOMNIDWA_BUILD_ROS=ON (plain CMake, no catkin); see docs/ros.md.</description>
  <maintainer email="omnidwa@example.org">omnidwa</maintainer>
  <license>see the omnidwa repository</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>std_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <build_depend>genmsg</build_depend>
  <build_depend>gencpp</build_depend>
  <build_depend>genpy</build_depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
