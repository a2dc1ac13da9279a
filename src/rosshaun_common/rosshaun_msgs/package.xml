<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the Rosshaun mower: controller state, status, stepper setpoints and feedback, SRF02 ranges, mode switching.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
