<launch>
  <!-- The robot base of check_safety_master_killed: initial.launch as robot/rosshaun-robot.service
       starts it (this roslaunch owns the master), on the simulator's clock and ptys. The simulator
       is started outside this roslaunch, so it lives on when the master dies. -->
  <arg name="device_dir" default="/tmp/rosshaun_safety_master" doc="the simulator's device links (the test passes its own)"/>
  <arg name="map" default="/tmp/rosshaun_safety_master/lawn" doc="map basename (the test passes its own)"/>
  <param name="/use_sim_time" value="true"/>
  <include file="$(find rosshaun_bringup)/launch/initial.launch">
    <arg name="mega_port" value="$(arg device_dir)/mega"/>
    <arg name="nano_port" value="$(arg device_dir)/nano_lidar"/>
    <arg name="joystick" value="false"/>
    <arg name="map" value="$(arg map)"/>
  </include>
  <!-- as sim.launch: the emulated Mega's bytes are paced on sim time (the later value wins) -->
  <param name="/serial_node/frame_timeout" value="3.0"/>
</launch>
