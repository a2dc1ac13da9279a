// The NodeHandle's hardware on an Arduino: the first hardware serial port, millis() as the clock.
#ifndef ROS_ARDUINO_HARDWARE_H_
#define ROS_ARDUINO_HARDWARE_H_

#include <Arduino.h>

#ifndef ROSSERIAL_BAUD
#define ROSSERIAL_BAUD 57600
#endif

class ArduinoHardware
{
  public:
    ArduinoHardware() : baud_(ROSSERIAL_BAUD) {}
    void setBaud(long baud) { baud_ = baud; }
    long getBaud() const { return baud_; }
    void init() { Serial.begin(baud_); }
    int read() { return Serial.read(); }
    void write(const uint8_t *data, int length) { Serial.write(data, length); }
    unsigned long time() { return millis(); }

  private:
    long baud_;
};

#endif
