#include "stepper_math.h"

namespace rosshaun {

namespace {
const float kTwoPi = 6.28318530717958647692f;
}

float stepsPerWheelRev(float motor_steps, float microsteps, float gear_ratio) {
  return motor_steps * microsteps * gear_ratio;
}

float stepPeriodMicros(float omega, float steps_per_wheel_rev) {
  const float speed = omega < 0.0f ? -omega : omega;
  if (speed == 0.0f || steps_per_wheel_rev <= 0.0f) return 0.0f;
  return kTwoPi * 1.0e6f / (speed * steps_per_wheel_rev);
}

bool timerSetting(float period_us, uint32_t f_cpu_hz, TimerSetting* out) {
  static const uint16_t kPrescalers[] = {1, 8, 64, 256, 1024};
  if (!(period_us > 0.0f)) return false;
  const float ticks = period_us * (static_cast<float>(f_cpu_hz) / 1.0e6f);
  for (uint8_t i = 0; i < sizeof(kPrescalers) / sizeof(kPrescalers[0]); ++i) {
    const float counts = ticks / kPrescalers[i];
    if (counts <= 65536.0f) {
      const float rounded = counts + 0.5f;
      uint32_t top_plus_one = static_cast<uint32_t>(rounded);
      if (top_plus_one < 2) top_plus_one = 2;  // at least one tick high and one low
      if (top_plus_one > 65536u) top_plus_one = 65536u;
      out->prescaler = kPrescalers[i];
      out->top = static_cast<uint16_t>(top_plus_one - 1);
      out->cs_bits = static_cast<uint8_t>(i + 1);
      return true;
    }
  }
  return false;
}

float settingPeriodMicros(const TimerSetting& setting, uint32_t f_cpu_hz) {
  return (static_cast<float>(setting.top) + 1.0f) * setting.prescaler * 1.0e6f / static_cast<float>(f_cpu_hz);
}

}  // namespace rosshaun
