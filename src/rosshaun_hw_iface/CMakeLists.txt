cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_hw_iface)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# Mega controller issue: interface node, state_mux, Razor IMU driver, odometry fusion.
catkin_install_python(PROGRAMS
  nodes/rosshaun_hw_iface_node
  nodes/state_mux
  nodes/razor_imu
  nodes/odom_fusion
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# rosserial bridge
catkin_install_python(PROGRAMS nodes/serial_node DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# wheel joint angles from the step counts, for robot_state_publisher
catkin_install_python(PROGRAMS nodes/wheel_joint_states DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
