<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_hw_iface</name>
  <version>0.1.0</version>
  <description>Interface to the Arduino Mega controller: rosserial bridge, hardware interface node, state_mux, odometry fusion.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosshaun_msgs</depend>
  <exec_depend>python3-serial</exec_depend>
  <depend>tf2_ros</depend>
  <depend>rosshaun_description</depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <!-- rosserial bridge -->
  <depend>rosserial_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-genmsg</exec_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- Mega controller rostests run the emulated Mega in the simulator -->
  <test_depend>rosshaun_sim</test_depend>
</package>
