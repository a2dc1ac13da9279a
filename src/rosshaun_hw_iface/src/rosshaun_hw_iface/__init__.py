"""rosshaun_hw_iface: ROS-free core of the package (importable without a roscore)."""
