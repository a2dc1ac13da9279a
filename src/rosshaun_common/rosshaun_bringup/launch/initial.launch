<launch>
  <!-- The robot base (thesis: initial.launch, started on or for the robot): robot model,
       rosserial bridge to the Mega, interface node, state_mux, 3sd scanner, teleop and velocity
       mux, and the launcher that loads mapping.launch (L1) or mowing.launch (R1). On a separate
       PC: pc.launch. See the bringup README for the multi-machine setup. -->
  <arg name="mode" default="idle" doc="launcher's initial mode: idle | mapping | mowing"/>
  <arg name="sim" default="false" doc="simulator instead of the robot's boards (sim.launch sets it)"/>
  <arg name="world" default="garden_default" doc="simulator world (sim only)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second (sim only)"/>
  <arg name="seed" default="0" doc="simulator random seed (sim only)"/>
  <arg name="device_dir" default="$(optenv ROSSHAUN_DEVICE_DIR /tmp/rosshaun)" doc="simulator device links (sim only)"/>
  <arg name="joystick" default="true" doc="PS3 pad (joy_node + ps3_2_cmd)"/>
  <arg name="joystick_dev" default="/dev/input/js0" doc="joystick device file"/>
  <arg name="pad_keyboard" default="false" doc="the pad's buttons on the keyboard (xterm)"/>
  <arg name="keyboard" default="false" doc="keyboard driving (xterm)"/>
  <arg name="imu" default="false" doc="razor_imu"/>
  <arg name="odom_fusion" default="false" doc="EKF of wheel odometry and IMU (needs imu)"/>
  <arg name="rviz" default="false" doc="rviz on this computer"/>
  <arg name="record" default="false" doc="rosbag record"/>
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename"/>
  <arg name="initial_pose_x" default="0.0" doc="mowing mode: amcl's initial pose x in map [m] (0: where the mapping drive started and ended)"/>
  <arg name="initial_pose_y" default="0.0" doc="mowing mode: amcl's initial pose y in map [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="mowing mode: amcl's initial yaw in map [rad]"/>
  <arg name="mega_port" default="$(eval device_dir + '/mega' if sim else '/dev/rosshaun_mega')" doc="the Mega's serial device"/>
  <arg name="nano_port" default="$(eval device_dir + '/nano_lidar' if sim else '/dev/rosshaun_nano')" doc="the scanner Nano's serial device"/>
  <arg name="robot_address" default="" doc="robot host to start the base on over ssh (empty: this computer)"/>
  <arg name="robot_user" default="$(optenv USER rosshaun)" doc="ssh user on the robot"/>
  <arg name="robot_env_loader" default="/opt/rosshaun/env.sh" doc="environment script on the robot"/>

  <include file="$(find rosshaun_bringup)/launch/rosshaun.launch" pass_all_args="true">
    <arg name="description" value="true"/>
    <arg name="rosserial" value="true"/>
    <arg name="hw_iface" value="true"/>
    <arg name="state_mux" value="true"/>
    <arg name="scanner" value="true"/>
    <arg name="mux" value="true"/>
    <arg name="launcher" value="true"/>
  </include>
  <!-- the wheel joints of the robot model, from the Mega's step counts -->
  <node pkg="rosshaun_hw_iface" type="wheel_joint_states" name="wheel_joint_states"/>
</launch>
