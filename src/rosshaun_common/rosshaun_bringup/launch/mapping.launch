<launch>
  <!-- Mapping mode (thesis 4.5; the launcher loads it on L1): SLAM builds the occupancy map,
       field_mapper records the lawn's corners (X: save_pose), and on L2 (save_maps) field_mapper
       writes <map>_perimeter.yaml and map_store writes <map>.yaml/.pgm. -->
  <arg name="map" default="$(eval optenv('ROSSHAUN_MAP', env('HOME') + '/.ros/rosshaun/garden'))" doc="map basename the maps are saved to"/>
  <arg name="slam_config" default="$(find rosshaun_bringup)/config/gmapping.yaml" doc="slam_gmapping parameters"/>

  <node pkg="rosshaun_navigation" type="slam_gmapping" name="slam_gmapping" output="screen">
    <rosparam command="load" file="$(arg slam_config)"/>
  </node>
  <include file="$(find automow_maps)/launch/field_mapper.launch">
    <arg name="map" value="$(arg map)"/>
  </include>
  <node pkg="rosshaun_bringup" type="map_store" name="map_store" output="screen"/>
</launch>
