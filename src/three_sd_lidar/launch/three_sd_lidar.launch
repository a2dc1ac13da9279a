<launch>
  <!-- The 3sd scanner's driver. On the robot the Nano is a USB serial device; in simulation
       pass the pty path the simulator prints. -->
  <arg name="port" default="$(optenv ROSSHAUN_LIDAR_PORT /dev/ttyUSB1)"/>
  <arg name="motion_compensation" default="true"/>
  <arg name="partial_sectors" default="true"/>

  <node pkg="three_sd_lidar" type="three_sd_lidar_node" name="three_sd_lidar" output="screen">
    <param name="port" value="$(arg port)"/>
    <param name="motion_compensation" value="$(arg motion_compensation)"/>
    <param name="partial_sectors" value="$(arg partial_sectors)"/>
  </node>
</launch>
