#include "controller.h"

namespace rosshaun {

namespace {

bool drives(State s) { return s == STATE_RUN || s == STATE_MOW; }

// A wheel may back off in BLOCKED: stopped, or turning against its last step command.
bool reverses(float wheel, float last) { return wheel == 0.0f || (wheel * last < 0.0f); }

}  // namespace

Controller::Controller(uint32_t link_timeout_ms)
    : state_(STATE_INIT),
      last_event_(EVENT_NONE),
      link_timeout_ms_(link_timeout_ms),
      last_sync_ms_(0),
      synced_(false),
      command_left_(0.0f),
      command_right_(0.0f),
      last_step_left_(0.0f),
      last_step_right_(0.0f),
      refused_setpoints_(0) {}

bool Controller::handle(Event event, bool e_switch_pressed) {
  const uint8_t guards = e_switch_pressed ? GUARD_NONE : GUARD_E_SWITCH_RELEASED;
  for (uint8_t i = 0; i < kTransitionCount; ++i) {
    const TransitionRow& row = kTransitions[i];
    if (row.state == state_ && row.event == event && (row.guards & guards) == row.guards) {
      last_event_ = event;
      enter(static_cast<State>(row.next));
      return true;
    }
  }
  return false;
}

void Controller::enter(State next) {
  if (next == state_) return;
  state_ = next;
  // Every change of state stops the motors; the next accepted setpoint starts them again.
  command_left_ = 0.0f;
  command_right_ = 0.0f;
}

void Controller::noteSync(uint32_t now_ms) {
  last_sync_ms_ = now_ms;
  synced_ = true;
}

uint32_t Controller::syncAge(uint32_t now_ms) const {
  return synced_ ? now_ms - last_sync_ms_ : 0xFFFFFFFFul;  // unsigned difference survives millis() wrap
}

bool Controller::linkUp(uint32_t now_ms) const { return synced_ && syncAge(now_ms) < link_timeout_ms_; }

void Controller::update(uint32_t now_ms, const Inputs& inputs) {
  if (inputs.e_switch) handle(EVENT_ESTOP, true);
  handle(linkUp(now_ms) ? EVENT_LINK_UP : EVENT_LINK_LOST, inputs.e_switch);
  const bool bumper = inputs.bumper_left || inputs.bumper_right;
  handle(bumper ? EVENT_BUMPER_CLOSED : EVENT_BUMPER_OPEN, inputs.e_switch);
}

bool Controller::request(const Request& req, bool e_switch_pressed, const char** why) {
  struct Step {
    uint8_t bit;
    Event event;
    const char* refusal;
  };
  const Step steps[] = {
      {Request::ESTOP, req.estop ? EVENT_ESTOP : EVENT_NONE, "estop refused"},
      {Request::RESET, req.reset ? EVENT_RESET : EVENT_NONE,
       e_switch_pressed ? "reset refused: e-switch still pressed" : "reset refused in this state"},
      {Request::START, req.start ? EVENT_START : EVENT_STOP, req.start ? "start refused in this state" : "stop refused"},
      {Request::MOW, req.mow ? EVENT_MOW_ON : EVENT_MOW_OFF, req.mow ? "mow refused: not running" : "mow off refused"},
  };
  bool accepted = true;
  *why = "";
  for (uint8_t i = 0; i < sizeof(steps) / sizeof(steps[0]); ++i) {
    const Step& step = steps[i];
    if (!(req.mask & step.bit) || step.event == EVENT_NONE) continue;
    if (handle(step.event, e_switch_pressed)) continue;
    if (kSatisfiedIn[step.event] & (1u << state_)) continue;
    if (accepted) *why = step.refusal;
    accepted = false;
  }
  return accepted;
}

bool Controller::setpoint(float left, float right) {
  if (drives(state_)) {
    command_left_ = left;
    command_right_ = right;
    if (left != 0.0f || right != 0.0f) {
      last_step_left_ = left;
      last_step_right_ = right;
    }
    return true;
  }
  if (state_ == STATE_BLOCKED && reverses(left, last_step_left_) && reverses(right, last_step_right_)) {
    command_left_ = left;
    command_right_ = right;
    return true;
  }
  command_left_ = 0.0f;
  command_right_ = 0.0f;
  if (left != 0.0f || right != 0.0f) ++refused_setpoints_;
  return left == 0.0f && right == 0.0f;
}

bool Controller::driveRelay() const { return drives(state_) || state_ == STATE_BLOCKED; }

bool Controller::cutterRelay() const { return state_ == STATE_MOW; }

}  // namespace rosshaun
