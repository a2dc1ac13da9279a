"""rosshaun_bringup: ROS-free cores of the bringup nodes (the mode launcher)."""
