<?xml version="1.0"?>
<package format="3">
  <name>automow_planning</name>
  <version>0.1.0</version>
  <description>Lane planning, blade control and cutting coverage for autonomous mowing.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>actionlib</depend>
  <depend>move_base_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>rosshaun_msgs</depend>
  <depend>rosshaun_description</depend>
  <depend>rosshaun_navigation</depend>
  <depend>automow_maps</depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
