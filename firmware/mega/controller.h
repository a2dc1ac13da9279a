// The Mega controller's state machine (thesis fig. 4.10) in plain C++: no Arduino header, so the
// same file builds for the atmega2560 and on the host for unit tests. The transitions come from
// the generated transition_table.h (from src/rosshaun_hw_iface/config/mega_transitions.yaml);
// this class adds what a table cannot say: level events from the inputs, the link watchdog, the
// outputs per state and the BLOCKED rule that only the inverse of the last step command drives.
#ifndef ROSSHAUN_MEGA_CONTROLLER_H
#define ROSSHAUN_MEGA_CONTROLLER_H

#include <stdint.h>

#include "transition_table.h"

namespace rosshaun {

struct Inputs {
  bool bumper_left;   // bumper contact closed
  bool bumper_right;  // the redundant second contact
  bool e_switch;      // hardware emergency switch pressed (HIGH)
};

// A mower_state request (MowerState.srv / ChangeState.msg: mask bits select the fields).
struct Request {
  static const uint8_t RESET = 1;
  static const uint8_t START = 2;
  static const uint8_t MOW = 4;
  static const uint8_t ESTOP = 8;
  uint8_t mask;
  bool reset;
  bool start;
  bool mow;
  bool estop;
};

class Controller {
 public:
  // link_timeout_ms: SLEEP once no time sync arrived for this long (motors stop with it).
  explicit Controller(uint32_t link_timeout_ms);

  State state() const { return state_; }
  Event lastEvent() const { return last_event_; }

  // Applies one event to the table; true when a row fired (the state may stay the same).
  bool handle(Event event, bool e_switch_pressed);

  // Call on every time sync from the host.
  void noteSync(uint32_t now_ms);
  bool linkUp(uint32_t now_ms) const;
  uint32_t syncAge(uint32_t now_ms) const;

  // Raises this loop's level events: ESTOP while the e-switch is pressed, LINK_UP / LINK_LOST from
  // the watchdog, BUMPER_CLOSED / BUMPER_OPEN from either contact.
  void update(uint32_t now_ms, const Inputs& inputs);

  // Handles a mower_state request in the order estop, reset, start/stop, mow on/off. Returns
  // whether every requested event fired or was already satisfied; *why names the first refusal.
  bool request(const Request& req, bool e_switch_pressed, const char** why);

  // The host's wheel speeds [rad/s]. In RUN and MOW they drive and become the last step command;
  // in BLOCKED only a wheel at zero or turning against the last step command is accepted; in every
  // other state the motors stay stopped. Returns whether the setpoint was accepted.
  bool setpoint(float left, float right);

  // What the motors run now [rad/s], zero outside the driving states.
  float commandLeft() const { return command_left_; }
  float commandRight() const { return command_right_; }

  bool driveRelay() const;   // stepper driver supply
  bool cutterRelay() const;  // blade motor, only in MOW
  uint16_t refusedSetpoints() const { return refused_setpoints_; }

 private:
  void enter(State next);

  State state_;
  Event last_event_;
  uint32_t link_timeout_ms_;
  uint32_t last_sync_ms_;
  bool synced_;
  float command_left_;
  float command_right_;
  float last_step_left_;
  float last_step_right_;
  uint16_t refused_setpoints_;
};

}  // namespace rosshaun

#endif
