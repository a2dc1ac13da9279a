<launch>
  <!-- Test fixture: stands in for mowing.launch with three idle nodes. -->
  <arg name="label" default="mow"/>
  <node pkg="rosshaun_bringup" type="idle_node" name="fixture_amcl"/>
  <node pkg="rosshaun_bringup" type="idle_node" name="fixture_planner"/>
  <node pkg="rosshaun_bringup" type="idle_node" name="fixture_$(arg label)_cutter"/>
</launch>
