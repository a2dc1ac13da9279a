<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_navigation</name>
  <version>0.1.0</version>
  <description>Mapping, localization and navigation for Rosshaun: gmapping, map_server, amcl and move_base replacements in Python.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_msgs</depend>
  <exec_depend>rosbash</exec_depend>
  <!-- amcl (issue 9) -->
  <depend>std_srvs</depend>
  <!-- move_base -->
  <depend>rosshaun_description</depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>actionlib_msgs</test_depend>
</package>
