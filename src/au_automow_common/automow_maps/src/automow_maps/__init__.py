"""automow_maps: ROS-free core of the package (importable without a roscore)."""
