<launch>
  <!-- Robot model and its static transforms (base_link -> base_footprint and the sensors). -->
  <arg name="dimensions" default="$(find rosshaun_description)/config/robot.yaml"
       doc="robot dimensions YAML the URDF is built from"/>
  <arg name="publish_frequency" default="20.0" doc="robot_state_publisher rate [Hz]"/>

  <param name="robot_description"
         command="$(find rosshaun_description)/scripts/generate_urdf --dimensions $(arg dimensions)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="$(arg publish_frequency)"/>
  </node>
</launch>
