"""rosshaun_sim: ROS-free core of the package (importable without a roscore)."""
