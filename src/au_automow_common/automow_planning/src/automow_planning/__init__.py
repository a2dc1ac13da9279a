"""automow_planning: ROS-free core of the package (importable without a roscore)."""
