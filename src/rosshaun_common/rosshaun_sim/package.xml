<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_sim</name>
  <version>0.1.0</version>
  <description>Garden and house simulator for Rosshaun that emulates the hardware at the serial ports.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>rosshaun_description</depend>
  <depend>rosshaun_navigation</depend>
  <depend>rosshaun_msgs</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <exec_depend>three_sd_lidar</exec_depend>
</package>
