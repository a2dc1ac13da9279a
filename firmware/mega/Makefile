# The Mega controller sketch, built with arduino-mk for the Arduino Mega 2560:
#   make            (from a built workspace's environment: source devel/setup.bash)
# Generated headers (ros_lib messages, the transition table) go to build folders, never committed.
BOARD_TAG = mega
BOARD_SUB = atmega2560
ARDUINO_DIR = /usr/share/arduino
ARDMK_DIR = /usr/share/arduino
AVR_TOOLS_DIR = /usr
ARDUINO_LIBS =
# Debian's Arduino core needs this.
CPPFLAGS += -DDECIMAL_DIG=17

WORKSPACE := $(abspath $(CURDIR)/../..)
TRANSITIONS_YAML := $(WORKSPACE)/src/rosshaun_hw_iface/config/mega_transitions.yaml
GENERATED_DIR := $(CURDIR)/build-generated
TRANSITION_HEADER := $(GENERATED_DIR)/transition_table.h

ROS_LIB_OUT := $(CURDIR)/build-ros_lib
include ../ros_lib/ros_lib.mk
CPPFLAGS += $(ROS_LIB_CPPFLAGS) -I$(GENERATED_DIR) $(shell /usr/bin/python3 $(CURDIR)/tools/drive_flags.py)

include $(ARDMK_DIR)/Arduino.mk

$(TRANSITION_HEADER): $(TRANSITIONS_YAML) tools/gen_transitions.py
	/usr/bin/python3 tools/gen_transitions.py $(TRANSITIONS_YAML) $@

$(LOCAL_OBJS): $(TRANSITION_HEADER) $(ROS_LIB_STAMP)

# ros_lib.mk defines the first rule; the sketch is what `make` builds.
.DEFAULT_GOAL := all
