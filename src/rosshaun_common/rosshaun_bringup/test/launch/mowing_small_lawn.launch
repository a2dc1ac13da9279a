<launch>
  <!-- NOT part of the test suite yet (it fails today, see the README's Status): the reproduction
       of where mowing stops, run by hand with
         rostest rosshaun_bringup mowing_small_lawn.launch
       End to end, mowing mode in small_lawn from saved files: the simulated robot base
       (sim.launch) is started, switched to mowing through the launcher, localizes, plans and
       mows; the blade's true path (ground truth pose and the Mega's blade relay) must cover at
       least 95 % of the cut area. -->
  <arg name="device_dir" value="/tmp/$(anon rosshaun_mow_devices)"/>
  <arg name="map" value="/tmp/$(anon rosshaun_mow_map)/lawn"/>
  <include file="$(find rosshaun_bringup)/launch/sim.launch">
    <arg name="world" value="small_lawn"/>
    <arg name="device_dir" value="$(arg device_dir)"/>
    <arg name="map" value="$(arg map)"/>
    <!-- the ground-truth map is in the world frame: amcl starts at the world's start pose -->
    <arg name="initial_pose_x" value="1.0"/>
    <arg name="initial_pose_y" value="1.0"/>
  </include>
  <test test-name="mowing_small_lawn" pkg="rosshaun_bringup" type="check_mowing" time-limit="2400.0">
    <param name="world" value="small_lawn"/>
    <param name="map" value="$(arg map)"/>
  </test>
</launch>
