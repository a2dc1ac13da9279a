// Include this in a sketch: ros::NodeHandle on the Arduino's Serial (as rosserial_arduino's ros.h).
// Message headers come from the generator (python3 -m rosshaun_hw_iface.rosserial.generator OUT).
#ifndef ROS_H_
#define ROS_H_

#include "ros/node_handle.h"

#if defined(ARDUINO)
#include "ArduinoHardware.h"
namespace ros
{
  typedef NodeHandle_<ArduinoHardware> NodeHandle;
}
#endif

#endif
