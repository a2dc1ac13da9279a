"""three_sd_lidar: ROS-free core of the package (importable without a roscore)."""
