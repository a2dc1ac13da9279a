// Step pulse timing for the two wheel steppers (thesis eq. 4.8-4.10), plain C++ for the host tests.
#ifndef ROSSHAUN_MEGA_STEPPER_MATH_H
#define ROSSHAUN_MEGA_STEPPER_MATH_H

#include <stdint.h>

namespace rosshaun {

// U = S * M * delta: microsteps per wheel revolution (eq. 4.8).
float stepsPerWheelRev(float motor_steps, float microsteps, float gear_ratio);

// p = 2 pi 10^6 / (omega S M delta): step period [us] for wheel speed |omega| [rad/s] (eq. 4.10);
// 0 for omega == 0 (stopped). The sign of omega only sets the DIR pin.
float stepPeriodMicros(float omega, float steps_per_wheel_rev);

// A 16-bit timer in fast PWM mode with TOP in ICRn: one step pulse (50 % duty) per period of
// (top + 1) * prescaler / f_cpu seconds. cs_bits are the CSn2..0 clock-select bits.
struct TimerSetting {
  uint16_t prescaler;
  uint16_t top;
  uint8_t cs_bits;
};

// The finest prescaler that holds period_us; false when the period is 0 (stop) or longer than the
// timer can count (the wheel is then as good as stopped and the firmware stops it).
bool timerSetting(float period_us, uint32_t f_cpu_hz, TimerSetting* out);

// The period a setting really produces [us], for the odometry error budget and the tests.
float settingPeriodMicros(const TimerSetting& setting, uint32_t f_cpu_hz);

}  // namespace rosshaun

#endif
