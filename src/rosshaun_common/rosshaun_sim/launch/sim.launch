<launch>
  <!-- The simulator alone: /clock at the real-time factor (every node runs on sim time),
       ground truth, and the device emulators named in `devices` on ptys. -->
  <arg name="world" default="garden_default"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="seed" default="0"/>
  <arg name="noise" default="true"/>
  <arg name="wetness" default="-1.0"/>
  <arg name="imu_yaw_jumps" default="false"/>
  <arg name="devices" default="[]"/>
  <arg name="device_dir" default="$(optenv ROSSHAUN_DEVICE_DIR /tmp/rosshaun)"/>
  <arg name="true_map" default=""/>
  <arg name="render_on_exit" default=""/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="rosshaun_sim" type="simulator" name="simulator" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="wetness" value="$(arg wetness)"/>
    <param name="imu_yaw_jumps" value="$(arg imu_yaw_jumps)"/>
    <rosparam param="devices" subst_value="true">$(arg devices)</rosparam>
    <param name="device_dir" value="$(arg device_dir)"/>
    <param name="true_map" value="$(arg true_map)"/>
    <param name="render_on_exit" value="$(arg render_on_exit)"/>
  </node>
</launch>
