<launch>
  <!-- The Mega controller's host side: interface node and state_mux (the rosserial bridge and
       the serial port are started by the bringup). odom_fusion and razor_imu are optional. -->
  <arg name="odom_fusion" default="false"/>
  <arg name="imu" default="false"/>
  <arg name="imu_port" default="/dev/ttyUSB1"/>

  <node pkg="rosshaun_hw_iface" type="rosshaun_hw_iface_node" name="rosshaun_hw_iface_node" output="screen">
    <!-- with odom_fusion the EKF owns odom -> base_link -->
    <param name="enable_odom_tf" value="$(eval not arg('odom_fusion'))"/>
  </node>
  <node pkg="rosshaun_hw_iface" type="state_mux" name="state_mux" output="screen">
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
</launch>
