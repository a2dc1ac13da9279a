<launch>
  <!-- The operator's PC (thesis: pc.launch): rviz with rviz/rosshaun.rviz (map, scan, particles,
       zones, plan, coverage, robot model). Against the robot: export ROS_MASTER_URI to the
       robot's master first (bringup README, "Robot and PC"). -->
  <arg name="rviz_config" default="$(find rosshaun_bringup)/rviz/rosshaun.rviz" doc="rviz configuration"/>
  <arg name="pc_address" default="" doc="start rviz on this host over ssh (empty: this computer)"/>
  <arg name="pc_user" default="$(optenv USER rosshaun)" doc="ssh user on the PC"/>
  <arg name="pc_env_loader" default="/opt/rosshaun/env.sh" doc="environment script on the PC"/>

  <!-- named, not default: a default machine would also take the nodes an including file adds later -->
  <machine if="$(eval pc_address != '')" name="pc" address="$(arg pc_address)" user="$(arg pc_user)"
           env-loader="$(arg pc_env_loader)"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)" machine="$(eval 'pc' if pc_address else '')"/>
</launch>
