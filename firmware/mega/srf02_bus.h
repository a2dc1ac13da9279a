// The SRF02 front bar on a serial bus (Serial1, 9600 8N2). The sensors disturb each other, so they
// are pinged one after another with command 0x54 ("real ranging in cm, send the result
// automatically": the datasheet's auto-feedback); only the pinged sensor may write on the bus.
#ifndef ROSSHAUN_MEGA_SRF02_BUS_H
#define ROSSHAUN_MEGA_SRF02_BUS_H

#include <stdint.h>

class Srf02Bus {
 public:
  static const uint8_t kSensors = 4;       // SrfRaw's order: left_front .. right_front
  static const uint32_t kTimeoutMs = 80;   // a ranging takes up to 70 ms

  void begin();
  // Call every loop: reads a pushed result, pings the next sensor. True when a sensor's range was
  // just updated.
  bool poll(uint32_t now_ms);

  uint16_t range_cm[kSensors] = {0, 0, 0, 0};  // 0 = no echo
  uint32_t measured_ms[kSensors] = {0, 0, 0, 0};
  uint16_t timeouts = 0;

 private:
  void ping(uint32_t now_ms);
  uint8_t current_ = 0;
  bool waiting_ = false;
  uint32_t pinged_ms_ = 0;
  uint8_t high_ = 0;
  bool have_high_ = false;
};

#endif
