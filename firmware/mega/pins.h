// Pin map of the Mega controller board. Step outputs are timer compare pins (thesis 4.3: TimerOne
// drives pins 11-13, TimerThree pins 2, 3, 5), the SRF02 bus is the second hardware serial port.
#ifndef ROSSHAUN_MEGA_PINS_H
#define ROSSHAUN_MEGA_PINS_H

namespace pins {
const uint8_t kLeftStep = 11;    // OC1A: Timer1
const uint8_t kRightStep = 5;    // OC3A: Timer3
const uint8_t kLeftDir = 22;
const uint8_t kRightDir = 24;
const uint8_t kRelayDrive = 30;  // stepper driver supply, HIGH = closed
const uint8_t kRelayCutter = 31; // blade motor, HIGH = closed
const uint8_t kBumperLeft = 40;  // contacts to ground, INPUT_PULLUP: LOW = closed
const uint8_t kBumperRight = 41;
const uint8_t kESwitch = 42;     // HIGH = pressed (the switch opens a pull-down loop)
const uint8_t kButtonStart = 43; // to ground, INPUT_PULLUP: LOW = pressed
const uint8_t kButtonReset = 44;
// Serial1 (pins 18 TX1, 19 RX1): SRF02 bus at 9600 baud, 8N2.
}  // namespace pins

#endif
