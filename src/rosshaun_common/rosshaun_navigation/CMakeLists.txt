cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_navigation)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS nodes/slam_gmapping nodes/map_server nodes/map_saver
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# amcl (issue 9)
catkin_install_python(PROGRAMS nodes/amcl DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/amcl.test)
endif()
# move_base
catkin_install_python(PROGRAMS nodes/move_base DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
