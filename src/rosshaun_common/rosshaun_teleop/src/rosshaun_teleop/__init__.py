"""rosshaun_teleop: ROS-free core of the package (importable without a roscore)."""
