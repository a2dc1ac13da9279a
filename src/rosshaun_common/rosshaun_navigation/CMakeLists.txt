cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_navigation)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS
  nodes/amcl
  nodes/map_saver
  nodes/map_server
  nodes/move_base
  nodes/slam_gmapping
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
