"""rosshaun_navigation: ROS-free core of the package (importable without a roscore)."""
