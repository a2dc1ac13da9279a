<launch>
  <!-- The robot base of initial.launch on rosshaun_sim's simulator: the emulated Mega and Nano
       sit on ptys behind the links device_dir/mega and device_dir/nano_lidar, and serial_node
       and three_sd_lidar_node open those instead of /dev/rosshaun_mega and /dev/rosshaun_nano.
       Nothing else differs from the robot. Every node runs on the simulator's /clock. -->
  <arg name="mode" default="idle" doc="launcher's initial mode: idle | mapping | mowing"/>
  <arg name="world" default="garden_default" doc="simulator world: built-in name or world YAML path"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second (1 to drive by hand)"/>
  <arg name="seed" default="0" doc="simulator random seed"/>
  <arg name="device_dir" default="$(optenv ROSSHAUN_DEVICE_DIR /tmp/rosshaun)" doc="where the simulator's device links go"/>
  <arg name="joystick" default="false" doc="a real PS3 pad on joystick_dev"/>
  <arg name="joystick_dev" default="/dev/input/js0" doc="joystick device file"/>
  <arg name="pad_keyboard" default="false" doc="the pad's buttons on the keyboard (xterm)"/>
  <arg name="keyboard" default="false" doc="keyboard driving (xterm)"/>
  <arg name="imu" default="false" doc="emulated Razor + razor_imu"/>
  <arg name="odom_fusion" default="false" doc="EKF of wheel odometry and IMU (needs imu)"/>
  <arg name="rviz" default="false" doc="rviz with the shipped config"/>
  <arg name="record" default="false" doc="rosbag record"/>
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename"/>
  <arg name="initial_pose_x" default="0.0" doc="mowing mode: amcl's initial pose x in map [m] (0: where the mapping drive started and ended)"/>
  <arg name="initial_pose_y" default="0.0" doc="mowing mode: amcl's initial pose y in map [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="mowing mode: amcl's initial yaw in map [rad]"/>

  <include file="$(find rosshaun_bringup)/launch/initial.launch" pass_all_args="true">
    <arg name="sim" value="true"/>
  </include>
</launch>
