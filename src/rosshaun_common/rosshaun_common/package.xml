<?xml version="1.0"?>
<package format="3">
  <name>rosshaun_common</name>
  <version>0.1.0</version>
  <description>Rosshaun robot software: bringup, description, messages, navigation, teleop and simulator.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rosshaun_bringup</exec_depend>
  <exec_depend>rosshaun_description</exec_depend>
  <exec_depend>rosshaun_msgs</exec_depend>
  <exec_depend>rosshaun_navigation</exec_depend>
  <exec_depend>rosshaun_teleop</exec_depend>
  <exec_depend>rosshaun_sim</exec_depend>

  <export>
    <metapackage/>
  </export>
</package>
