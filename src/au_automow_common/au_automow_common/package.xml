<?xml version="1.0"?>
<package format="3">
  <name>au_automow_common</name>
  <version>0.1.0</version>
  <description>Field recording, zone computation, lane planning, blade control and coverage for autonomous mowing.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>automow_maps</exec_depend>
  <exec_depend>automow_planning</exec_depend>

  <export>
    <metapackage/>
  </export>
</package>
