#include "steppers.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <util/atomic.h>

#include "pins.h"
#include "stepper_math.h"

namespace steppers {

namespace {

float g_steps_per_rev = 3200.0f;
volatile int32_t g_left_steps = 0;
volatile int32_t g_right_steps = 0;
volatile int8_t g_left_dir = 0;
volatile int8_t g_right_dir = 0;

// One 16-bit timer with its registers, so both wheels share the code.
struct Channel {
  volatile uint8_t* tccra;
  volatile uint8_t* tccrb;
  volatile uint16_t* icr;
  volatile uint16_t* ocra;
  volatile uint16_t* tcnt;
  volatile uint8_t* timsk;
  uint8_t step_pin;
  uint8_t dir_pin;
  bool dir_inverted;
  volatile int8_t* dir;
};

Channel g_left = {&TCCR1A, &TCCR1B, &ICR1, &OCR1A, &TCNT1, &TIMSK1, pins::kLeftStep, pins::kLeftDir, false,
                  &g_left_dir};
Channel g_right = {&TCCR3A, &TCCR3B, &ICR3, &OCR3A, &TCNT3, &TIMSK3, pins::kRightStep, pins::kRightDir, true,
                   &g_right_dir};

void halt(Channel& c) {
  *c.tccrb = 0;      // clock off
  *c.tccra = 0;      // compare output disconnected: the pin is a plain output again
  *c.timsk = 0;
  digitalWrite(c.step_pin, LOW);
  *c.dir = 0;
}

void drive(Channel& c, float omega) {
  rosshaun::TimerSetting setting;
  if (!rosshaun::timerSetting(rosshaun::stepPeriodMicros(omega, g_steps_per_rev), F_CPU, &setting)) {
    halt(c);
    return;
  }
  const bool forward = omega > 0.0f;
  digitalWrite(c.dir_pin, (forward != c.dir_inverted) ? HIGH : LOW);
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    *c.dir = forward ? 1 : -1;
    // Mode 14 (fast PWM, TOP = ICRn), non-inverting on OCnA: one rising edge per period.
    *c.tccra = _BV(COM1A1) | _BV(WGM11);
    *c.icr = setting.top;
    *c.ocra = setting.top / 2;
    if (*c.tcnt > setting.top) *c.tcnt = 0;  // ICR is not double-buffered: never count past a lower TOP
    *c.timsk = _BV(TOIE1);
    *c.tccrb = _BV(WGM13) | _BV(WGM12) | setting.cs_bits;
  }
}

}  // namespace

void begin(float steps_per_wheel_rev) {
  g_steps_per_rev = steps_per_wheel_rev;
  pinMode(pins::kLeftStep, OUTPUT);
  pinMode(pins::kRightStep, OUTPUT);
  pinMode(pins::kLeftDir, OUTPUT);
  pinMode(pins::kRightDir, OUTPUT);
  stop();
}

void run(float left, float right) {
  drive(g_left, left);
  drive(g_right, right);
}

void stop() {
  halt(g_left);
  halt(g_right);
}

int32_t leftSteps() {
  int32_t v;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = g_left_steps; }
  return v;
}

int32_t rightSteps() {
  int32_t v;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = g_right_steps; }
  return v;
}

}  // namespace steppers

// One overflow per period = one step pulse issued.
ISR(TIMER1_OVF_vect) { steppers::g_left_steps += steppers::g_left_dir; }
ISR(TIMER3_OVF_vect) { steppers::g_right_steps += steppers::g_right_dir; }
