cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_navigation)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# move_base
catkin_install_python(PROGRAMS nodes/move_base DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
