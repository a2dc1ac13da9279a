// Host-side driver of the firmware's Controller and step math for the pytest tests: reads one
// command per line on stdin and answers one line on stdout, so the Python tests can run the same
// scenarios against the firmware sources that they run against the emulated Mega.
//
//   new TIMEOUT_MS                  fresh controller (INIT)
//   event NAME E_SWITCH             handle one event            -> fired 0|1 + status
//   sync NOW_MS                     a time sync from the host   -> status
//   update NOW_MS BL BR E_SWITCH    level events of one loop    -> status
//   request MASK RESET START MOW ESTOP E_SWITCH                 -> accepted 0|1 + status + why
//   setpoint LEFT RIGHT             host wheel speeds [rad/s]   -> accepted 0|1 + status
//   period OMEGA U                  step period [us]
//   timer PERIOD_US F_CPU           timer setting               -> ok prescaler top cs period_us
//
// status: "state S event E left L right R drive D cutter C"
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "controller.h"
#include "stepper_math.h"

using namespace rosshaun;

namespace {

const char* const kStateNames[] = {"INIT", "IDLE", "RUN", "MOW", "BLOCKED", "ERROR", "SLEEP"};

struct EventName {
  const char* name;
  Event event;
};
const EventName kEvents[] = {
    {"LINK_UP", EVENT_LINK_UP},       {"LINK_LOST", EVENT_LINK_LOST},         {"START", EVENT_START},
    {"STOP", EVENT_STOP},             {"MOW_ON", EVENT_MOW_ON},               {"MOW_OFF", EVENT_MOW_OFF},
    {"BUMPER_CLOSED", EVENT_BUMPER_CLOSED}, {"BUMPER_OPEN", EVENT_BUMPER_OPEN}, {"ESTOP", EVENT_ESTOP},
    {"RESET", EVENT_RESET},
};

bool eventByName(const std::string& name, Event* out) {
  for (const EventName& e : kEvents) {
    if (name == e.name) {
      *out = e.event;
      return true;
    }
  }
  return false;
}

std::string status(const Controller& c) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "state %s event %d left %.6g right %.6g drive %d cutter %d",
                kStateNames[c.state()], static_cast<int>(c.lastEvent()), c.commandLeft(), c.commandRight(),
                c.driveRelay() ? 1 : 0, c.cutterRelay() ? 1 : 0);
  return buf;
}

}  // namespace

int main() {
  Controller* controller = new Controller(450);
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string cmd;
    in >> cmd;
    if (cmd == "new") {
      unsigned long timeout = 0;
      in >> timeout;
      delete controller;
      controller = new Controller(timeout);
      std::cout << status(*controller) << "\n";
    } else if (cmd == "event") {
      std::string name;
      int e_switch = 0;
      in >> name >> e_switch;
      Event event;
      if (!eventByName(name, &event)) {
        std::cout << "error unknown event " << name << "\n";
      } else {
        const bool fired = controller->handle(event, e_switch != 0);
        std::cout << "fired " << (fired ? 1 : 0) << " " << status(*controller) << "\n";
      }
    } else if (cmd == "sync") {
      unsigned long now = 0;
      in >> now;
      controller->noteSync(now);
      std::cout << status(*controller) << "\n";
    } else if (cmd == "update") {
      unsigned long now = 0;
      int bl = 0, br = 0, es = 0;
      in >> now >> bl >> br >> es;
      Inputs inputs = {bl != 0, br != 0, es != 0};
      controller->update(now, inputs);
      std::cout << status(*controller) << "\n";
    } else if (cmd == "request") {
      int mask = 0, reset = 0, start = 0, mow = 0, estop = 0, es = 0;
      in >> mask >> reset >> start >> mow >> estop >> es;
      Request req = {static_cast<uint8_t>(mask), reset != 0, start != 0, mow != 0, estop != 0};
      const char* why = "";
      const bool accepted = controller->request(req, es != 0, &why);
      std::cout << "accepted " << (accepted ? 1 : 0) << " " << status(*controller) << " why " << why << "\n";
    } else if (cmd == "setpoint") {
      float left = 0, right = 0;
      in >> left >> right;
      const bool accepted = controller->setpoint(left, right);
      std::cout << "accepted " << (accepted ? 1 : 0) << " " << status(*controller) << "\n";
    } else if (cmd == "period") {
      float omega = 0, steps = 0;
      in >> omega >> steps;
      std::printf("%.9g\n", stepPeriodMicros(omega, steps));
      std::fflush(stdout);
    } else if (cmd == "timer") {
      float period = 0;
      unsigned long f_cpu = 0;
      in >> period >> f_cpu;
      TimerSetting s;
      if (timerSetting(period, f_cpu, &s)) {
        std::printf("ok %u %u %u %.9g\n", s.prescaler, s.top, s.cs_bits, settingPeriodMicros(s, f_cpu));
      } else {
        std::printf("none\n");
      }
      std::fflush(stdout);
    } else if (!cmd.empty()) {
      std::cout << "error unknown command " << cmd << "\n";
    }
    std::cout.flush();
  }
  delete controller;
  return 0;
}
