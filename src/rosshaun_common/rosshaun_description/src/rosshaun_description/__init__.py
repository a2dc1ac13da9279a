"""rosshaun_description: ROS-free core of the package (importable without a roscore)."""
