cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_hw_iface)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# rosserial bridge
catkin_install_python(PROGRAMS nodes/serial_node DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
