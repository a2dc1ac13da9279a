<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_description</name>
  <version>0.1.0</version>
  <description>Rosshaun's robot model: a URDF generated from one YAML of dimensions that the other packages read too.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
