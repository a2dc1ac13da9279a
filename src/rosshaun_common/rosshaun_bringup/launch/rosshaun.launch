<launch>
  <!-- Rosshaun's top-level launch file (thesis listing 4.5): every node is behind its own
       argument, false by default, so one line changes what runs. initial.launch (the robot
       base), sim.launch (the same on the simulator) and pc.launch (rviz) set these for the usual
       cases. The bringup README's table lists every argument. -->

  <!-- what to run: modes, simulator, visualisation, recording -->
  <arg name="mode" default="idle" doc="idle | mapping | mowing: with launcher the launcher's initial mode, without it mapping.launch / mowing.launch directly"/>
  <arg name="sim" default="false" doc="start rosshaun_sim's simulator and point the drivers at its ptys instead of the USB boards"/>
  <arg name="world" default="garden_default" doc="simulator world: built-in name or path to a world YAML (sim only)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second (sim only)"/>
  <arg name="seed" default="0" doc="simulator random seed (sim only)"/>
  <arg name="device_dir" default="$(optenv ROSSHAUN_DEVICE_DIR /tmp/rosshaun)" doc="where the simulator puts its device links mega, nano_lidar, razor_imu (sim only)"/>
  <arg name="rviz" default="false" doc="rviz with rviz/rosshaun.rviz (pc.launch)"/>
  <arg name="record" default="false" doc="rosbag record the topics in record_topics"/>
  <arg name="record_prefix" default="$(eval env('HOME') + '/.ros/rosshaun/rosshaun')" doc="bag file prefix (rosbag record -o)"/>
  <arg name="record_topics" default="/tf /tf_static /scan /mobil_base_controller/odom /mobil_base_controller/cmd_vel /status /map /amcl_pose /particlecloud /ground_truth/odom" doc="topics to record"/>

  <!-- the robot base (initial.launch turns these on) -->
  <arg name="description" default="false" doc="robot model and static transforms (robot_state_publisher)"/>
  <arg name="rosserial" default="false" doc="serial_node: rosserial bridge to the Mega on mega_port"/>
  <arg name="hw_iface" default="false" doc="rosshaun_hw_iface_node: cmd_vel -> stepper setpoints, step counts -> odometry and odom -> base_link"/>
  <arg name="state_mux" default="false" doc="state_mux: pad and cutter_control state requests -> change_state"/>
  <arg name="scanner" default="false" doc="three_sd_lidar_node: the 3sd scanner on nano_port, publishes scan"/>
  <arg name="mux" default="false" doc="velocity mux: joy_vel, key_vel, nav_vel -> mobil_base_controller/cmd_vel"/>
  <arg name="joystick" default="false" doc="PS3 pad on joystick_dev (joy_node + ps3_2_cmd)"/>
  <arg name="joystick_dev" default="/dev/input/js0" doc="joystick device file"/>
  <arg name="pad_keyboard" default="false" doc="the PS3 pad's buttons on the keyboard (ps3_keyboard in an xterm + ps3_2_cmd)"/>
  <arg name="keyboard" default="false" doc="keyboard driving (key_teleop in an xterm, publishes key_vel)"/>
  <arg name="launcher" default="false" doc="launcher: swaps mapping.launch and mowing.launch on launch_state"/>
  <arg name="imu" default="false" doc="razor_imu on imu_port (in sim: the emulated Razor)"/>
  <arg name="odom_fusion" default="false" doc="odom_fusion EKF (wheel odometry + IMU) owns odom -> base_link; needs imu"/>

  <!-- ports, files, calibration -->
  <arg name="mega_port" default="$(eval device_dir + '/mega' if sim else '/dev/rosshaun_mega')" doc="the Mega's serial device (udev name by serial id; the simulator's pty link in sim)"/>
  <arg name="mega_baud" default="57600" doc="the Mega firmware's baud rate"/>
  <arg name="mega_frame_timeout" default="$(eval 3.0 if sim else 0.5)" doc="serial_node ~frame_timeout [s wall]: in sim the emulated Mega's bytes are paced on sim time, and a loaded machine can stall the simulator mid-frame for longer than 0.5 s"/>
  <arg name="nano_port" default="$(eval device_dir + '/nano_lidar' if sim else '/dev/rosshaun_nano')" doc="the scanner Nano's serial device"/>
  <arg name="imu_port" default="$(eval device_dir + '/razor_imu' if sim else '/dev/ttyUSB1')" doc="the Razor IMU's serial device"/>
  <arg name="wheel_radius_multiplier" default="$(eval 0.99 if sim else 1.0)" doc="odometry calibration: effective rolling radius / nominal (about 1 % slip on grass)"/>
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename: map.yaml/.pgm, map_perimeter.yaml, map_coverage.*"/>
  <arg name="initial_pose_x" default="0.0" doc="mowing mode: amcl's initial pose x in map [m] (0: where the mapping drive started and ended)"/>
  <arg name="initial_pose_y" default="0.0" doc="mowing mode: amcl's initial pose y in map [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="mowing mode: amcl's initial yaw in map [rad]"/>

  <!-- a mode other than idle, mapping or mowing stops here, naming the value -->
  <arg name="mode_index" value="$(eval ['idle', 'mapping', 'mowing'].index(mode))"/>

  <!-- machines: empty = everything on this computer -->
  <arg name="robot_address" default="" doc="host name of the robot's Pi; robot nodes are started there over ssh"/>
  <arg name="robot_user" default="$(optenv USER rosshaun)" doc="ssh user on the robot"/>
  <arg name="robot_env_loader" default="/opt/rosshaun/env.sh" doc="script on the robot that sources the workspace (robot/setup_robot.sh installs it)"/>

  <group if="$(arg sim)">
    <include file="$(find rosshaun_sim)/launch/sim.launch">
      <arg name="world" value="$(arg world)"/>
      <arg name="real_time_factor" value="$(arg real_time_factor)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="device_dir" value="$(arg device_dir)"/>
      <arg name="devices" value="$(eval '[nano_lidar, mega, razor_imu]' if imu else '[nano_lidar, mega]')"/>
    </include>
  </group>

  <!-- on this computer (before the robot's machine becomes roslaunch's default below) -->
  <include if="$(arg rviz)" file="$(find rosshaun_bringup)/launch/pc.launch"/>
  <node if="$(arg record)" pkg="rosbag" type="record" name="record" args="-o $(arg record_prefix) $(arg record_topics)"/>

  <!-- the robot's nodes: on robot_address when given (the default machine for every node after
       it, included files too; so keep this group last) -->
  <group>
    <machine if="$(eval robot_address != '')" name="robot" address="$(arg robot_address)"
             user="$(arg robot_user)" env-loader="$(arg robot_env_loader)" default="true"/>
    <include if="$(arg description)" file="$(find rosshaun_description)/launch/description.launch"/>

    <node if="$(arg rosserial)" pkg="rosshaun_hw_iface" type="serial_node" name="serial_node" output="screen">
      <param name="port" value="$(arg mega_port)"/>
      <param name="baud" value="$(arg mega_baud)"/>
      <param name="frame_timeout" value="$(arg mega_frame_timeout)"/>
    </node>
    <node if="$(arg hw_iface)" pkg="rosshaun_hw_iface" type="rosshaun_hw_iface_node" name="rosshaun_hw_iface_node" output="screen">
      <param name="wheel_radius_multiplier" value="$(arg wheel_radius_multiplier)"/>
      <!-- with odom_fusion the EKF owns odom -> base_link -->
      <param name="enable_odom_tf" value="$(eval not odom_fusion)"/>
    </node>
    <node if="$(arg state_mux)" pkg="rosshaun_hw_iface" type="state_mux" name="state_mux" output="screen">
      <rosparam command="load" file="$(find rosshaun_hw_iface)/config/state_mux.yaml"/>
    </node>
    <node if="$(arg imu)" pkg="rosshaun_hw_iface" type="razor_imu" name="razor_imu" output="screen">
      <param name="port" value="$(arg imu_port)"/>
    </node>
    <node if="$(arg odom_fusion)" pkg="rosshaun_hw_iface" type="odom_fusion" name="odom_fusion" output="screen">
      <param name="publish_tf" value="true"/>
      <remap from="odom" to="mobil_base_controller/odom"/>
      <remap from="imu_data" to="imu"/>
    </node>

    <include if="$(arg scanner)" file="$(find three_sd_lidar)/launch/three_sd_lidar.launch">
      <arg name="port" value="$(arg nano_port)"/>
    </include>

    <include file="$(find rosshaun_teleop)/launch/teleop.launch">
      <arg name="mux" value="$(arg mux)"/>
      <arg name="joystick" value="$(arg joystick)"/>
      <arg name="joystick_dev" value="$(arg joystick_dev)"/>
      <arg name="pad_keyboard" value="$(arg pad_keyboard)"/>
      <arg name="keyboard" value="$(arg keyboard)"/>
    </include>

    <node if="$(arg launcher)" pkg="rosshaun_bringup" type="launcher" name="launcher" output="screen">
      <param name="initial_mode" value="$(arg mode)"/>
      <rosparam param="modes" subst_value="true">
        mapping: {file: rosshaun_bringup/mapping.launch, args: {map: "$(arg map)"}}
        mowing: {file: rosshaun_bringup/mowing.launch, args: {map: "$(arg map)", initial_pose_x: $(arg initial_pose_x),
                 initial_pose_y: $(arg initial_pose_y), initial_pose_a: $(arg initial_pose_a)}}
      </rosparam>
    </node>
    <include if="$(eval mode == 'mapping' and not launcher)" file="$(find rosshaun_bringup)/launch/mapping.launch">
      <arg name="map" value="$(arg map)"/>
    </include>
    <include if="$(eval mode == 'mowing' and not launcher)" file="$(find rosshaun_bringup)/launch/mowing.launch">
      <arg name="map" value="$(arg map)"/>
      <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
      <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
      <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
    </include>
  </group>
</launch>
