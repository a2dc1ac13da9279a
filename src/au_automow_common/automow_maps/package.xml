<?xml version="1.0"?>
<package format="3">
  <name>automow_maps</name>
  <version>0.1.0</version>
  <description>Records the lawn perimeter and publishes boundary, safety zone and cut area.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>rosshaun_msgs</depend>
  <depend>rosshaun_navigation</depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>rostest</test_depend>
  <build_depend>roslaunch</build_depend>
  <test_depend>python3-pytest</test_depend>
</package>
