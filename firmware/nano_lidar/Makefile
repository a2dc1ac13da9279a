# Builds the 3sd turret sketch for the Arduino Nano (ATmega328P) with Debian's arduino-mk.
#   make            build into build-nano-atmega328/
#   make upload     flash it (MONITOR_PORT=/dev/ttyUSB1 make upload)
BOARD_TAG = nano
BOARD_SUB = atmega328
ARDUINO_DIR = /usr/share/arduino
ARDMK_DIR = /usr/share/arduino
MONITOR_PORT ?= /dev/ttyUSB1
# avr-libc's float.h lacks DECIMAL_DIG, which newer libstdc++ headers expect.
CPPFLAGS += -DDECIMAL_DIG=17
CPPFLAGS += -Wall

include $(ARDMK_DIR)/Arduino.mk
