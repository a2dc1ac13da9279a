<launch>
  <!-- Test fixture: stands in for mapping.launch with two idle nodes. -->
  <node pkg="rosshaun_bringup" type="idle_node" name="fixture_slam"/>
  <node pkg="rosshaun_bringup" type="idle_node" name="fixture_field_mapper"/>
</launch>
