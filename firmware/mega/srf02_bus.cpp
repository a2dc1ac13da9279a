#include "srf02_bus.h"

#include <Arduino.h>

namespace {
const uint8_t kRangeCmAutoTx = 0x54;
}

void Srf02Bus::begin() {
  Serial1.begin(9600, SERIAL_8N2);
  waiting_ = false;
}

void Srf02Bus::ping(uint32_t now_ms) {
  while (Serial1.available()) Serial1.read();  // nothing but the pinged sensor may be on the bus
  Serial1.write(current_);                      // sensor addresses 0..3
  Serial1.write(kRangeCmAutoTx);
  waiting_ = true;
  have_high_ = false;
  pinged_ms_ = now_ms;
}

bool Srf02Bus::poll(uint32_t now_ms) {
  if (!waiting_) {
    ping(now_ms);
    return false;
  }
  while (Serial1.available()) {
    const uint8_t b = static_cast<uint8_t>(Serial1.read());
    if (!have_high_) {
      high_ = b;
      have_high_ = true;
      continue;
    }
    range_cm[current_] = static_cast<uint16_t>((high_ << 8) | b);
    measured_ms[current_] = now_ms;
    current_ = (current_ + 1) % kSensors;
    waiting_ = false;
    return true;
  }
  if (now_ms - pinged_ms_ > kTimeoutMs) {  // no answer: that sensor reads "no echo"
    range_cm[current_] = 0;
    measured_ms[current_] = now_ms;
    ++timeouts;
    current_ = (current_ + 1) % kSensors;
    waiting_ = false;
    return true;
  }
  return false;
}
