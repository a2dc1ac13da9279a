# Make fragment for a firmware build that uses our ros_lib. In a sketch's Makefile:
#
#   ROS_LIB_OUT   := $(CURDIR)/build-ros_lib        # generated headers (never committed)
#   ROS_LIB_TYPES :=                                # empty: the generator's FIRMWARE_TYPES
#   include ../ros_lib/ros_lib.mk
#   CPPFLAGS += $(ROS_LIB_CPPFLAGS)                 # (arduino-mk: CXXFLAGS_STD / CPPFLAGS)
#   $(OBJS): $(ROS_LIB_STAMP)
#
# The generator needs the built workspace's environment (source devel/setup.bash).
ROS_LIB_DIR := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
ROS_LIB_OUT ?= $(CURDIR)/build-ros_lib
ROS_LIB_TYPES ?=
ROS_LIB_STAMP := $(ROS_LIB_OUT)/.generated
ROS_LIB_CPPFLAGS := -I$(ROS_LIB_DIR) -I$(ROS_LIB_OUT)

$(ROS_LIB_STAMP):
	/usr/bin/python3 -m rosshaun_hw_iface.rosserial.generator $(ROS_LIB_OUT) $(ROS_LIB_TYPES)
	touch $@

ros_lib: $(ROS_LIB_STAMP)
.PHONY: ros_lib
