<launch>
  <!-- Rosshaun's top-level launch file. Every part is behind an argument; the navigation,
       teleop, hardware and simulator parts are added here as their packages land (see the
       bringup issue). Today it starts the robot model only. -->
  <arg name="description" default="true" doc="robot model and static transforms (robot_state_publisher)"/>

  <include if="$(arg description)" file="$(find rosshaun_description)/launch/description.launch"/>
</launch>
