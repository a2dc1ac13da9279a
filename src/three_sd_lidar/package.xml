<?xml version="1.0"?>
<package format="3">
  <name>three_sd_lidar</name>
  <version>0.1.0</version>
  <description>Driver, filters and Nano firmware of the 3sd scanning range sensor (Sharp IR + two ultrasonic sensors on a stepper turret).</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>rosshaun_description</depend>
  <exec_depend>python3-serial</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>nav_msgs</test_depend>
</package>
