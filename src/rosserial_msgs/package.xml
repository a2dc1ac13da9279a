<?xml version="1.0"?>
<package format="3">
  <name>rosserial_msgs</name>
  <version>0.1.0</version>
  <description>The messages of the rosserial protocol (TopicInfo, Log, RequestParam) under rosserial's own package name, so that type names and md5 sums match what rosserial devices are built with.</description>
  <maintainer email="dev@rosshaun.invalid">Rosshaun developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-genmsg</test_depend>
</package>
