cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_teleop)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS
  nodes/cmd_vel_mux
  nodes/joy_node
  nodes/key_teleop
  nodes/ps3_2_cmd
  nodes/ps3_keyboard
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
