<launch>
  <!-- Mapping mode: records the lawn's corners on save_pose and writes them on save_maps. -->
  <arg name="map" default="$(optenv ROSSHAUN_MAP ~/.ros/rosshaun/garden)"/>
  <rosparam ns="field" command="load" file="$(find automow_maps)/config/zones.yaml"/>
  <param name="field/map" value="$(arg map)"/>
  <node pkg="automow_maps" type="field_mapper" name="field_mapper" output="screen"/>
</launch>
