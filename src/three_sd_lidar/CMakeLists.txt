cmake_minimum_required(VERSION 3.0.2)
project(three_sd_lidar)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS nodes/three_sd_lidar_node scripts/calibrate_sharp
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
