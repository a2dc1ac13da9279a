<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_teleop</name>
  <version>0.1.0</version>
  <description>Manual control of Rosshaun: joystick driver (replaces joy), PS3 pad mapping, keyboard teleop, a PS3 pad on the keyboard and a velocity mux (replaces yocs_cmd_vel_mux).</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosshaun_msgs</depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
