// Step pulses for the two wheel steppers from Timer1 (left, pin 11) and Timer3 (right, pin 5) in
// fast PWM with TOP in ICRn and 50 % duty; the overflow ISR counts every step up or down by
// direction: the robot's odometry (thesis 4.3, "Encoder").
#ifndef ROSSHAUN_MEGA_STEPPERS_H
#define ROSSHAUN_MEGA_STEPPERS_H

#include <stdint.h>

namespace steppers {

void begin(float steps_per_wheel_rev);
// Wheel speeds [rad/s], positive = forward; 0 stops the pulses (and so does a speed too slow to
// time). The right motor is mounted mirrored, so its DIR pin is inverted.
void run(float left, float right);
void stop();
// Cumulative microsteps, positive = forward, read atomically.
int32_t leftSteps();
int32_t rightSteps();

}  // namespace steppers

#endif
