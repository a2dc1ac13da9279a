<launch>
  <!-- Mowing mode's planning part: lane planner, blade interlock and coverage map. Needs
       field_publisher's zone parameters (field/), map_server's map, amcl and move_base. -->
  <arg name="map" default="$(optenv ROSSHAUN_MAP ~/.ros/rosshaun/garden)"/>
  <arg name="autostart" default="true"/>
  <include file="$(find automow_maps)/launch/field_publisher.launch">
    <arg name="map" value="$(arg map)"/>
  </include>
  <rosparam command="load" file="$(find automow_planning)/config/planning.yaml"/>
  <node pkg="automow_planning" type="path_planner" name="path_planner" output="screen">
    <param name="autostart" value="$(arg autostart)"/>
  </node>
  <node pkg="automow_planning" type="cutter_control" name="cutter_control" output="screen"/>
  <node pkg="automow_planning" type="cutting_coverage" name="cutting_coverage" output="screen"/>
</launch>
