<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, configuration, scripts and the mode launcher that start Rosshaun on the robot, on a PC and in the simulator.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>rosshaun_description</exec_depend>
  <exec_depend>rosshaun_msgs</exec_depend>
  <exec_depend>rosshaun_teleop</exec_depend>
  <exec_depend>rosshaun_hw_iface</exec_depend>
  <exec_depend>rosshaun_navigation</exec_depend>
  <exec_depend>rosshaun_sim</exec_depend>
  <exec_depend>three_sd_lidar</exec_depend>
  <exec_depend>automow_maps</exec_depend>
  <exec_depend>automow_planning</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
