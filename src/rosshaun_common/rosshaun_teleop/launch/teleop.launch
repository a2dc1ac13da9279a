<launch>
  <!-- Manual control: PS3 pad and/or keyboard into the velocity mux, whose output goes to the
       base controller. -->
  <arg name="joystick" default="false" doc="read a pad from joystick_dev (joy_node + ps3_2_cmd)"/>
  <arg name="joystick_dev" default="/dev/input/js0" doc="joystick device file"/>
  <arg name="pad_keyboard" default="false" doc="PS3 pad on the keyboard (ps3_keyboard + ps3_2_cmd); needs a terminal"/>
  <arg name="keyboard" default="false" doc="keyboard teleop (key_teleop, publishes key_vel); needs a terminal"/>
  <arg name="mux" default="true" doc="velocity mux (joy_vel, key_vel, nav_vel -> cmd_vel_out)"/>
  <arg name="cmd_vel_out" default="mobil_base_controller/cmd_vel" doc="where the mux's output goes"/>

  <node if="$(arg joystick)" pkg="rosshaun_teleop" type="joy_node" name="joy_node">
    <param name="dev" value="$(arg joystick_dev)"/>
  </node>
  <node if="$(arg pad_keyboard)" pkg="rosshaun_teleop" type="ps3_keyboard" name="ps3_keyboard"
        output="screen" launch-prefix="xterm -e">
    <rosparam command="load" file="$(find rosshaun_teleop)/config/ps3.yaml"/>
  </node>
  <node if="$(eval joystick or pad_keyboard)" pkg="rosshaun_teleop" type="ps3_2_cmd" name="ps3_2_cmd">
    <rosparam command="load" file="$(find rosshaun_teleop)/config/ps3.yaml"/>
  </node>
  <node if="$(arg keyboard)" pkg="rosshaun_teleop" type="key_teleop" name="key_teleop"
        output="screen" launch-prefix="xterm -e"/>
  <node if="$(arg mux)" pkg="rosshaun_teleop" type="cmd_vel_mux" name="cmd_vel_mux">
    <param name="yaml_cfg_file" value="$(find rosshaun_teleop)/config/cmd_vel_mux.yaml"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_out)"/>
  </node>
</launch>
