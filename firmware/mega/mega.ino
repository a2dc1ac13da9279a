// Rosshaun's Arduino Mega controller (thesis 4.3): the seven-state machine, timer-driven step
// pulses with step counting, the SRF02 front bar, bumper, e-switch, buttons and relays, over
// rosserial. The state machine and the step period math live in controller.cpp and
// stepper_math.cpp (plain C++, unit-tested on the host); this file wires them to the hardware.
//
// Publishes srf_raw (SrfRaw), ardu_status (Status, 10 Hz), stepper_feedback (StepperFeedback,
// 20 Hz); subscribes stepper_setpoint (StepperSetpoint); serves mower_state (MowerState).
#include <ros.h>
#include <rosshaun_msgs/MowerState.h>
#include <rosshaun_msgs/SrfRaw.h>
#include <rosshaun_msgs/Status.h>
#include <rosshaun_msgs/StepperFeedback.h>
#include <rosshaun_msgs/StepperSetpoint.h>

#include "controller.h"
#include "pins.h"
#include "srf02_bus.h"
#include "stepper_math.h"
#include "steppers.h"

namespace {

// S * M * delta of robot.yaml's drive section; the build passes them (see Makefile).
#ifndef MOTOR_STEPS_PER_REV
#error "MOTOR_STEPS_PER_REV, MICROSTEPS and GEAR_RATIO come from the Makefile (robot.yaml)"
#endif
const float kStepsPerWheelRev = rosshaun::stepsPerWheelRev(MOTOR_STEPS_PER_REV, MICROSTEPS, GEAR_RATIO);

// The host's stepper_setpoint stream (20 Hz from the interface node) is the link's heartbeat:
// without it for this long the controller sleeps and the motors stop (within 0.5 s).
const uint32_t kLinkTimeoutMs = 450;
const uint32_t kFeedbackPeriodMs = 50;
const uint32_t kStatusPeriodMs = 100;
const uint32_t kDebounceMs = 20;

ros::NodeHandle nh;
rosshaun::Controller controller(kLinkTimeoutMs);
Srf02Bus srf_bus;

rosshaun_msgs::StepperFeedback feedback_msg;
rosshaun_msgs::Status status_msg;
rosshaun_msgs::SrfRaw srf_msg;
ros::Publisher feedback_pub("stepper_feedback", &feedback_msg);
ros::Publisher status_pub("ardu_status", &status_msg);
ros::Publisher srf_pub("srf_raw", &srf_msg);

// Debounced digital input: relay switching spikes read as 1 on some pins (thesis 6).
struct Input {
  uint8_t pin;
  bool active_high;
  bool state;
  bool raw;
  uint32_t since_ms;
  bool read(uint32_t now_ms) {
    const bool level = digitalRead(pin) == HIGH;
    const bool value = active_high ? level : !level;
    if (value != raw) {
      raw = value;
      since_ms = now_ms;
    } else if (value != state && now_ms - since_ms >= kDebounceMs) {
      state = value;
    }
    return state;
  }
};

Input bumper_left = {pins::kBumperLeft, false, false, false, 0};
Input bumper_right = {pins::kBumperRight, false, false, false, 0};
Input e_switch = {pins::kESwitch, true, false, false, 0};
Input button_start = {pins::kButtonStart, false, false, false, 0};
Input button_reset = {pins::kButtonReset, false, false, false, 0};

rosshaun::Inputs inputs = {false, false, false};
bool start_was_pressed = false;
bool reset_was_pressed = false;
uint16_t loop_time_us = 0;

float applied_left = 0.0f;
float applied_right = 0.0f;

void applyOutputs() {
  // The blade goes off in the same loop as the bumper closes: the firmware does it, not the host.
  digitalWrite(pins::kRelayCutter, controller.cutterRelay() ? HIGH : LOW);
  digitalWrite(pins::kRelayDrive, controller.driveRelay() ? HIGH : LOW);
  const float left = controller.commandLeft();
  const float right = controller.commandRight();
  if (left == applied_left && right == applied_right) return;  // timers only change with the command
  applied_left = left;
  applied_right = right;
  if (left == 0.0f && right == 0.0f) {
    steppers::stop();
  } else {
    steppers::run(left, right);
  }
}

void onSetpoint(const rosshaun_msgs::StepperSetpoint& sp) {
  controller.noteSync(millis());
  controller.setpoint(sp.left, sp.right);
  applyOutputs();
}
ros::Subscriber<rosshaun_msgs::StepperSetpoint> setpoint_sub("stepper_setpoint", &onSetpoint);

void onMowerState(const rosshaun_msgs::MowerState::Request& req, rosshaun_msgs::MowerState::Response& res) {
  rosshaun::Request r = {req.mask, req.reset, req.start, req.mow, req.estop};
  const char* why = "";
  res.accepted = controller.request(r, inputs.e_switch, &why);
  res.state = controller.state();
  res.message = why;
  applyOutputs();
}
ros::ServiceServer<rosshaun_msgs::MowerState::Request, rosshaun_msgs::MowerState::Response> mower_state_srv(
    "mower_state", &onMowerState);

void readInputs(uint32_t now) {
  inputs.bumper_left = bumper_left.read(now);
  inputs.bumper_right = bumper_right.read(now);
  inputs.e_switch = e_switch.read(now);
  // The robot's buttons raise the same events as the service, on the press.
  const bool start = button_start.read(now);
  const bool reset = button_reset.read(now);
  if (start && !start_was_pressed) {
    controller.handle(controller.state() == rosshaun::STATE_IDLE ? rosshaun::EVENT_START : rosshaun::EVENT_STOP,
                      inputs.e_switch);
  }
  if (reset && !reset_was_pressed) controller.handle(rosshaun::EVENT_RESET, inputs.e_switch);
  start_was_pressed = start;
  reset_was_pressed = reset;
}

void publishFeedback() {
  feedback_msg.header.stamp = nh.now();
  feedback_msg.left_steps = steppers::leftSteps();
  feedback_msg.right_steps = steppers::rightSteps();
  feedback_msg.left = controller.commandLeft();
  feedback_msg.right = controller.commandRight();
  feedback_pub.publish(&feedback_msg);
}

void publishStatus(uint32_t now) {
  status_msg.header.stamp = nh.now();
  status_msg.state = controller.state();
  status_msg.last_event = controller.lastEvent();
  status_msg.bumper_left = inputs.bumper_left;
  status_msg.bumper_right = inputs.bumper_right;
  status_msg.e_switch = inputs.e_switch;
  status_msg.button_start = start_was_pressed;
  status_msg.button_reset = reset_was_pressed;
  status_msg.relay_drive = controller.driveRelay();
  status_msg.relay_cutter = controller.cutterRelay();
  status_msg.loop_time_us = loop_time_us;
  const uint32_t age = controller.syncAge(now);
  status_msg.sync_age_ms = age;
  status_pub.publish(&status_msg);
}

void publishSrf(uint32_t now) {
  srf_msg.header.stamp = nh.now();
  for (uint8_t i = 0; i < Srf02Bus::kSensors; ++i) {
    srf_msg.range_cm[i] = srf_bus.range_cm[i];
    srf_msg.age_ms[i] = now - srf_bus.measured_ms[i];
  }
  srf_pub.publish(&srf_msg);
}

uint32_t next_feedback_ms = 0;
uint32_t next_status_ms = 0;

}  // namespace

void setup() {
  pinMode(pins::kRelayDrive, OUTPUT);
  pinMode(pins::kRelayCutter, OUTPUT);
  digitalWrite(pins::kRelayDrive, LOW);
  digitalWrite(pins::kRelayCutter, LOW);
  pinMode(pins::kBumperLeft, INPUT_PULLUP);
  pinMode(pins::kBumperRight, INPUT_PULLUP);
  pinMode(pins::kESwitch, INPUT);
  pinMode(pins::kButtonStart, INPUT_PULLUP);
  pinMode(pins::kButtonReset, INPUT_PULLUP);
  steppers::begin(kStepsPerWheelRev);
  srf_bus.begin();
  nh.initNode();
  nh.advertise(feedback_pub);
  nh.advertise(status_pub);
  nh.advertise(srf_pub);
  nh.subscribe(setpoint_sub);
  nh.advertiseService(mower_state_srv);
}

void loop() {
  const uint32_t start_us = micros();
  const uint32_t now = millis();
  nh.spinOnce();
  readInputs(now);
  controller.update(now, inputs);
  applyOutputs();
  if (srf_bus.poll(now) && nh.connected()) publishSrf(now);
  if (nh.connected() && static_cast<int32_t>(now - next_feedback_ms) >= 0) {
    next_feedback_ms = now + kFeedbackPeriodMs;
    publishFeedback();
  }
  if (nh.connected() && static_cast<int32_t>(now - next_status_ms) >= 0) {
    next_status_ms = now + kStatusPeriodMs;
    publishStatus(now);
  }
  const uint32_t took = micros() - start_us;
  loop_time_us = took > 0xFFFF ? 0xFFFF : static_cast<uint16_t>(took);
}
