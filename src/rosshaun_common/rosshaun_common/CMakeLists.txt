cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_common)
find_package(catkin REQUIRED)
catkin_metapackage()
