<launch>
  <!-- The main job's stack (started by `./rosshaun demo`, i.e. rosrun rosshaun_bringup demo):
       the simulated robot base of sim.launch, starting idle, and the scripted operator who does
       the mapping drive (mapping_drive: L1, start, drive 1 m inside the lawn, X at the corners,
       L2). The demo node itself then switches to mowing and judges the result. -->
  <arg name="world" default="garden_default" doc="simulator world: built-in name or world YAML path"/>
  <arg name="real_time_factor" default="4.0" doc="simulated seconds per wall second"/>
  <arg name="seed" default="0" doc="simulator random seed"/>
  <arg name="device_dir" default="$(optenv ROSSHAUN_DEVICE_DIR /tmp/rosshaun)" doc="where the simulator's device links go"/>
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename the mapping drive saves to and mowing reads (the demo passes OUT/maps/WORLD)"/>

  <include file="$(find rosshaun_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="device_dir" value="$(arg device_dir)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="joystick" value="false"/>
  </include>
  <!-- The operator drives round the flower bed and the pond 0.6 m off their edges
       (mapping_drive's ~island_offset) and field_mapper saves those loops as they are
       (field_mapper/no_go_inset 0). Saved 0.3 m inside the loops, the plan reached the lawn
       between the pond and the shrub (a plan of session 6's run 4 map: 93.9 -> 95.9 % of its cut
       area), but the mower came as close to the flower bed as the zones' margins allow and, with
       amcl 0.1-0.3 m off, met its border stones (below the scan plane) and was lost (session 7's
       demo run 4). -->
  <node pkg="rosshaun_bringup" type="mapping_drive" name="mapping_drive" output="screen">
    <param name="world" value="$(arg world)"/>
  </node>
</launch>
