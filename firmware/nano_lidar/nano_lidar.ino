// 3sd scanner turret on the Arduino Nano (thesis 4.2.3, listing 4.2).
//
// Forever: home on the fork light barrier, then sweep MAX_POSITION + 1 rays, one microstep per
// loop at the pulse period of RUN_RPM. Between steps it reads the Sharp IR sensor and pings the
// ultrasonic sensors; each step's (ir, us_left, us_right) goes into a ring buffer. The host asks
// with a request and gets what the buffer holds; the frame format (lidar_protocol.h) is
// documented in src/three_sd_lidar/src/three_sd_lidar/protocol.py and the package README, and
// the host-side tests check the bytes are identical. When the host stops asking the turret stops and the Nano sleeps.
//
// Ultrasonic timing: an echo from 1 m takes 5.8 ms, longer than one step (3.4 ms). So the left
// sensor pings on even steps and the right one on odd steps, each echo is timed by pin-change
// interrupts over two steps, and an entry enters the buffer two steps after it was taken.

#include <avr/interrupt.h>
#include <avr/sleep.h>

#include "lidar_protocol.h"

// --- pins -------------------------------------------------------------------------------------
const uint8_t STEP_PIN = 3;
const uint8_t DIR_PIN = 4;
const uint8_t ENABLE_PIN = 5;        // stepper driver enable, active low
const uint8_t HOME_PIN = 2;          // fork light barrier, LOW when the vane blocks it
const uint8_t US_LEFT_TRIG_PIN = 6;
const uint8_t US_RIGHT_TRIG_PIN = 7;
const uint8_t US_LEFT_ECHO_PIN = 8;  // PB0, PCINT0
const uint8_t US_RIGHT_ECHO_PIN = 9; // PB1, PCINT1
const uint8_t IR_PIN = A0;

// --- turret -----------------------------------------------------------------------------------
const long MOTOR_STEPS = 48;         // 7.5 deg full steps
const long MICROSTEPS = 16;          // fixed on the driver: 0.46875 deg per step
const float RUN_RPM = 23.0;          // 3.4 ms per step: 1.6 s sweep + 0.4 s homing = one scan in 2 s
const long HOMING_SPEEDUP = 4;       // homing runs back this much faster (nothing is measured)
const uint16_t MAX_POSITION = 469;   // rays 0..469 cover -110 .. +109.84 deg
const uint16_t HOMING_STEP_LIMIT = 2 * MOTOR_STEPS * MICROSTEPS;  // two turns without the barrier
const uint8_t DIR_TOWARDS_HOME = LOW;  // homing turns right, sweeps turn left (positive angles)
const unsigned long STEP_PULSE_US = 60UL * 1000000UL / MOTOR_STEPS / MICROSTEPS / RUN_RPM;
const unsigned long HOMING_PULSE_US = STEP_PULSE_US / HOMING_SPEEDUP;

// --- sensors ----------------------------------------------------------------------------------
// Sharp equation (thesis eq. 4.2); refit with `rosrun three_sd_lidar calibrate_sharp`.
const float SHARP_SLOPE = 163.99403636;  // [V cm]
const float SHARP_OFFSET = 1.000759;     // [V]
const float SHARP_MAX_VOLTAGE = 3.0;     // above it the curve folds over: no distance
const float AREF_NOMINAL = 3.46;         // AREF is wired to the 3.3 V pin; measured 3.46 V
const float BANDGAP_VOLTS = 1.1;         // internal reference used to track AREF drift
const uint8_t IR_SAMPLES = 3;            // ADC readings averaged per step
const unsigned long US_MAX_ECHO_US = 2 * STEP_PULSE_US - 300;  // two steps minus trigger time

// --- host link --------------------------------------------------------------------------------
const long BAUD = 115200;
const unsigned long CONNECTION_TIMEOUT_MS = 1000;  // no request for this long: sleep
// 14 + 8 * 6 = 62 bytes fit the 64-byte serial TX buffer, so answering never blocks stepping;
// the host asks every 20 ms, when about five new entries are waiting.
const uint8_t ENTRIES_PER_FRAME = 8;
static_assert(ENTRIES_PER_FRAME <= lidar::MAX_ENTRIES, "more entries than the protocol allows");

// --- ring buffer ------------------------------------------------------------------------------
struct Entry {
  lidar::Entry readings;
  uint16_t taken_ms;  // low 16 bits of millis() when the step was measured
};

const uint8_t RING_SIZE = 64;
Entry ring[RING_SIZE];
uint8_t ring_head = 0;     // next slot to write
uint8_t ring_count = 0;
uint16_t ring_last_position = 0;  // step of the newest entry in the ring

// --- ultrasonic echo capture (pin-change interrupt) ------------------------------------------
struct Echo {
  volatile unsigned long rise_us;
  volatile unsigned long width_us;  // 0 until the echo ended
  volatile bool high;
};
Echo echo_left = {0, 0, false};
Echo echo_right = {0, 0, false};
uint8_t last_echo_pins = 0;

ISR(PCINT0_vect) {
  const unsigned long now = micros();
  const uint8_t pins = PINB & 0x03;
  const uint8_t changed = pins ^ last_echo_pins;
  last_echo_pins = pins;
  Echo *echoes[2] = {&echo_left, &echo_right};
  for (uint8_t i = 0; i < 2; ++i) {
    if (!(changed & (1 << i))) continue;
    Echo *e = echoes[i];
    if (pins & (1 << i)) {
      e->rise_us = now;
      e->high = true;
    } else if (e->high) {
      e->width_us = now - e->rise_us;
      e->high = false;
    }
  }
}

// --- state ------------------------------------------------------------------------------------
enum State { HOMING, SWEEPING, DRAINING, SLEEPING };
State state = HOMING;
uint8_t sweep_number = 0;
uint16_t position = 0;
unsigned long last_step_us = 0;
unsigned long last_request_ms = 0;

// An entry waits two steps for its ping to finish before it enters the ring.
struct Pending {
  Entry entry;
  uint16_t position;
  bool used;
};
Pending pending[2];

float arefVolts() {
  // Measure the 1.1 V bandgap against AREF: a drooping 3.3 V rail reads as a higher count.
  ADMUX = (ADMUX & 0xF0) | 0x0E;
  delayMicroseconds(250);
  ADCSRA |= _BV(ADSC);
  while (ADCSRA & _BV(ADSC)) {}
  const uint16_t raw = ADC;
  if (raw == 0) return AREF_NOMINAL;
  const float aref = BANDGAP_VOLTS * 1024.0 / raw;
  // The bandgap itself varies by about 10 %: trust it only near the nominal value.
  return (aref > 0.9 * AREF_NOMINAL && aref < 1.1 * AREF_NOMINAL) ? aref : AREF_NOMINAL;
}

uint16_t readIrMillimetres() {
  const float aref = arefVolts();
  uint16_t sum = 0;
  for (uint8_t i = 0; i < IR_SAMPLES; ++i) sum += analogRead(IR_PIN);
  const float voltage = aref * (sum / (float)IR_SAMPLES) / 1024.0;
  return lidar::sharpMillimetres(voltage, SHARP_SLOPE, SHARP_OFFSET, SHARP_MAX_VOLTAGE);
}

void triggerPing(uint8_t trig_pin, Echo &echo) {
  noInterrupts();
  echo.width_us = 0;
  echo.high = false;
  interrupts();
  digitalWrite(trig_pin, HIGH);
  delayMicroseconds(10);
  digitalWrite(trig_pin, LOW);
}

uint16_t echoMillimetres(Echo &echo) {
  noInterrupts();
  const unsigned long width = echo.width_us;
  interrupts();
  return lidar::echoMillimetres(width, US_MAX_ECHO_US);
}

void pushEntry(const Entry &entry, uint16_t step) {
  ring[ring_head] = entry;
  ring_head = (ring_head + 1) % RING_SIZE;
  if (ring_count < RING_SIZE) {
    ++ring_count;
  }  // else the oldest entry was overwritten: the host sees the gap in positions
  ring_last_position = step;
}

void stepOnce(uint8_t direction) {
  digitalWrite(DIR_PIN, direction);
  digitalWrite(STEP_PIN, HIGH);
  delayMicroseconds(2);
  digitalWrite(STEP_PIN, LOW);
}

bool waitForStepTime(unsigned long period_us = STEP_PULSE_US) {
  // True when the next step is due; the loop keeps serving requests meanwhile.
  const unsigned long now = micros();
  if (now - last_step_us < period_us) return false;
  last_step_us = now;
  return true;
}

void finishPending(uint8_t slot) {
  Pending &p = pending[slot];
  if (!p.used) return;
  if (slot == 0) {
    p.entry.readings.us_left_mm = echoMillimetres(echo_left);
  } else {
    p.entry.readings.us_right_mm = echoMillimetres(echo_right);
  }
  pushEntry(p.entry, p.position);
  p.used = false;
}

void measureStep() {
  // The slot of this parity holds the entry from two steps ago: its echo window is over.
  const uint8_t slot = position & 1;
  finishPending(slot);
  Pending &p = pending[slot];
  p.entry.readings.ir_mm = readIrMillimetres();
  p.entry.readings.us_left_mm = 0;
  p.entry.readings.us_right_mm = 0;
  p.entry.taken_ms = (uint16_t)millis();
  p.position = position;
  p.used = true;
  if (slot == 0) {
    triggerPing(US_LEFT_TRIG_PIN, echo_left);
  } else {
    triggerPing(US_RIGHT_TRIG_PIN, echo_right);
  }
}

void sendFrame() {
  const uint8_t n = ring_count < ENTRIES_PER_FRAME ? ring_count : ENTRIES_PER_FRAME;
  const uint8_t first = (ring_head + RING_SIZE - ring_count) % RING_SIZE;
  // The frame's newest entry is n - 1 after the oldest in the ring.
  const uint16_t frame_position = ring_last_position - (ring_count - n);
  lidar::Entry entries[ENTRIES_PER_FRAME];
  uint16_t age = 0;
  for (uint8_t k = 0; k < n; ++k) entries[k] = ring[(first + k) % RING_SIZE].readings;
  if (n > 0) age = (uint16_t)millis() - ring[(first + n - 1) % RING_SIZE].taken_ms;
  uint8_t frame[lidar::HEADER_SIZE + ENTRIES_PER_FRAME * lidar::ENTRY_SIZE];
  const uint16_t size = lidar::encodeFrame(frame, entries, n, sweep_number,
                                           n > 0 ? frame_position : position, MAX_POSITION,
                                           (uint16_t)STEP_PULSE_US, age);
  Serial.write(frame, size);
  ring_count -= n;
}

// Answers every complete request that arrived.
void serveRequests() {
  static lidar::RequestParser parser;
  while (Serial.available() > 0) {
    if (parser.feed(Serial.read())) {
      sendFrame();
      last_request_ms = millis();
    }
  }
}

void startHoming() {
  state = HOMING;
  ring_count = 0;
  pending[0].used = pending[1].used = false;
  position = 0;
}

void goToSleep() {
  digitalWrite(ENABLE_PIN, HIGH);
  state = SLEEPING;
  // Idle sleep keeps the USART running: the next request byte wakes the Nano.
  while (Serial.available() == 0) {
    set_sleep_mode(SLEEP_MODE_IDLE);
    sleep_enable();
    sleep_cpu();
    sleep_disable();
  }
  digitalWrite(ENABLE_PIN, LOW);
  last_request_ms = millis();
  startHoming();
}

void setup() {
  pinMode(STEP_PIN, OUTPUT);
  pinMode(DIR_PIN, OUTPUT);
  pinMode(ENABLE_PIN, OUTPUT);
  pinMode(HOME_PIN, INPUT_PULLUP);
  pinMode(US_LEFT_TRIG_PIN, OUTPUT);
  pinMode(US_RIGHT_TRIG_PIN, OUTPUT);
  pinMode(US_LEFT_ECHO_PIN, INPUT);
  pinMode(US_RIGHT_ECHO_PIN, INPUT);
  analogReference(EXTERNAL);
  digitalWrite(ENABLE_PIN, LOW);
  PCICR |= _BV(PCIE0);
  PCMSK0 |= _BV(PCINT0) | _BV(PCINT1);
  Serial.begin(BAUD);
  last_request_ms = millis();
  startHoming();
}

void loop() {
  serveRequests();
  if (millis() - last_request_ms > CONNECTION_TIMEOUT_MS) {
    goToSleep();
    return;
  }
  switch (state) {
    case HOMING:
      if (digitalRead(HOME_PIN) == LOW) {
        ++sweep_number;
        position = 0;
        state = SWEEPING;
        last_step_us = micros();
        measureStep();
      } else if (waitForStepTime(HOMING_PULSE_US)) {
        stepOnce(DIR_TOWARDS_HOME);
        if (++position > HOMING_STEP_LIMIT) goToSleep();  // barrier broken: stop, not spin
      }
      break;
    case SWEEPING:
      if (waitForStepTime()) {
        if (position == MAX_POSITION) {
          finishPending((position + 1) & 1);
          state = DRAINING;
        } else {
          stepOnce(!DIR_TOWARDS_HOME);
          ++position;
          measureStep();
        }
      }
      break;
    case DRAINING:
      // The last entry's echo window closes one step later; then the host empties the ring.
      if (pending[position & 1].used && waitForStepTime()) finishPending(position & 1);
      if (!pending[0].used && !pending[1].used && ring_count == 0) startHoming();
      break;
    case SLEEPING:
      break;
  }
}
