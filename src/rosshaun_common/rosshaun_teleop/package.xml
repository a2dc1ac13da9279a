<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_teleop</name>
  <version>0.1.0</version>
  <description>Manual control of Rosshaun: joystick driver, PS3 pad mapping, keyboard teleop and velocity mux.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosshaun_msgs</depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
