<launch>
  <!-- Mowing mode (thesis 4.6; the launcher loads it on R1): map_server serves the saved map,
       amcl localizes in it, move_base drives (its velocities go to the mux's nav_vel input),
       field_publisher computes boundary, safety zone and cut area from the perimeter file (and
       the keepout mask move_base's global planner obeys),
       path_planner sends the lanes to move_base, cutter_control switches the blade only inside
       the cut area and cutting_coverage maps where the blade was. -->
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename: map.yaml and map_perimeter.yaml are read"/>
  <arg name="autostart" default="true" doc="path_planner starts mowing at once (false: wait for path_planner/resume)"/>
  <arg name="amcl_config" default="$(find rosshaun_bringup)/config/amcl.yaml" doc="amcl parameters"/>
  <arg name="initial_pose_x" default="0.0" doc="amcl's initial pose x in map [m] (where mapping started: the map origin)"/>
  <arg name="initial_pose_y" default="0.0" doc="amcl's initial pose y in map [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="amcl's initial yaw in map [rad]"/>
  <arg name="keepout" default="true" doc="move_base's global planner keeps the robot's centre out of field_publisher's field/keepout (beyond the boundary, round the no-go islands)"/>

  <node pkg="rosshaun_navigation" type="map_server" name="map_server" args="$(arg map).yaml" output="screen"/>
  <node pkg="rosshaun_navigation" type="amcl" name="amcl" output="screen">
    <rosparam command="load" file="$(arg amcl_config)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
  </node>
  <node pkg="rosshaun_navigation" type="move_base" name="move_base" output="screen">
    <remap from="cmd_vel" to="nav_vel"/>
    <remap from="odom" to="mobil_base_controller/odom"/>
    <param if="$(arg keepout)" name="global_costmap/keepout_topic" value="field/keepout"/>
    <!-- Sensed marks nothing has seen again for 5 s (2.5 sweeps of the turret) are dropped: false
         echoes the robot drove past stayed beside the chassis, out of every sensor's view, and
         blocked the turns at lane ends (demo session 9, run A: in 19 of its first 28 stalls, 5 s
         without a safe command, the only sensed marks near the robot were 1-7 cells of false
         echoes beside the chassis, more than 0.2 m from any real obstacle). -->
    <param name="local_costmap/mark_decay_time" value="5.0"/>
    <param name="global_costmap/mark_decay_time" value="5.0"/>
  </node>
  <include file="$(find automow_planning)/launch/automow.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="autostart" value="$(arg autostart)"/>
  </include>
</launch>
