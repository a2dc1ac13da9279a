<launch>
  <!-- Mowing mode: publishes boundary, safety zone and cut area from the perimeter file. -->
  <arg name="map" default="$(optenv ROSSHAUN_MAP ~/.ros/rosshaun/garden)"/>
  <arg name="perimeter_file" default=""/>
  <rosparam ns="field" command="load" file="$(find automow_maps)/config/zones.yaml"/>
  <param name="field/map" value="$(arg map)"/>
  <param name="field/perimeter_file" value="$(arg perimeter_file)"/>
  <node pkg="automow_maps" type="field_publisher" name="field_publisher" output="screen" required="true"/>
</launch>
