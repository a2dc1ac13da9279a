# The Arduino Mega controller's state machine (thesis fig. 4.10): the one table of
# (state, event [, guard]) -> next state. The firmware build generates its C++ table from this
# file (firmware/mega/tools/gen_transitions.py), the firmware's host tests and the emulated Mega's
# tests (rosshaun_sim) both check their machine against it, and the interface node names
# Status.last_event with the event list. An event with no row for the current state changes
# nothing. States are ControllerState's constants, in the same order.
#
# Level events are raised by the firmware on every loop while their condition holds (ESTOP while
# the e-switch is pressed, LINK_LOST while no time sync arrived within the link timeout,
# BUMPER_CLOSED / BUMPER_OPEN from the two bumper contacts); command events come from the
# mower_state service or the robot's buttons.

states: [INIT, IDLE, RUN, MOW, BLOCKED, ERROR, SLEEP]

# code: the number in Status.last_event (0 = no event yet). satisfied_in: the states in which a
# mower_state request for this event counts as done even when no row fires (start while already
# running is accepted, start in ERROR is refused).
events:
  - {name: LINK_UP,        code: 1,  kind: level,   satisfied_in: [IDLE, RUN, MOW, BLOCKED, ERROR]}
  - {name: LINK_LOST,      code: 2,  kind: level,   satisfied_in: [SLEEP, ERROR]}
  - {name: START,          code: 3,  kind: command, satisfied_in: [RUN, MOW]}
  - {name: STOP,           code: 4,  kind: command, satisfied_in: [INIT, IDLE, SLEEP]}
  - {name: MOW_ON,         code: 5,  kind: command, satisfied_in: [MOW]}
  - {name: MOW_OFF,        code: 6,  kind: command, satisfied_in: [INIT, IDLE, RUN, BLOCKED, ERROR, SLEEP]}
  - {name: BUMPER_CLOSED,  code: 7,  kind: level,   satisfied_in: [BLOCKED]}
  - {name: BUMPER_OPEN,    code: 8,  kind: level,   satisfied_in: [INIT, IDLE, RUN, MOW, ERROR, SLEEP]}
  - {name: ESTOP,          code: 9,  kind: command, satisfied_in: [ERROR]}
  - {name: RESET,          code: 10, kind: command, satisfied_in: [INIT, IDLE, RUN, MOW, BLOCKED, SLEEP]}

# Guards are conditions on the inputs; a row with a guard fires only while it holds.
guards:
  - {name: E_SWITCH_RELEASED, doc: "the hardware e-switch is not pressed (not HIGH)"}

# [state, event, guard or "-", next state]
transitions:
  - [INIT,    LINK_UP,       -, IDLE]
  - [INIT,    ESTOP,         -, ERROR]

  - [IDLE,    START,         -, RUN]
  - [IDLE,    ESTOP,         -, ERROR]
  - [IDLE,    LINK_LOST,     -, SLEEP]

  - [RUN,     MOW_ON,        -, MOW]
  - [RUN,     STOP,          -, IDLE]
  - [RUN,     BUMPER_CLOSED, -, BLOCKED]
  - [RUN,     ESTOP,         -, ERROR]
  - [RUN,     LINK_LOST,     -, SLEEP]

  - [MOW,     MOW_OFF,       -, RUN]
  - [MOW,     STOP,          -, IDLE]
  - [MOW,     BUMPER_CLOSED, -, BLOCKED]
  - [MOW,     ESTOP,         -, ERROR]
  - [MOW,     LINK_LOST,     -, SLEEP]

  # Only the inverse of the last step command drives here (to back off the obstacle).
  - [BLOCKED, BUMPER_OPEN,   -, RUN]
  - [BLOCKED, STOP,          -, IDLE]
  - [BLOCKED, ESTOP,         -, ERROR]
  - [BLOCKED, LINK_LOST,     -, SLEEP]

  # Latched: nothing but a reset with the e-switch released leaves ERROR, not even a lost link.
  - [ERROR,   RESET,         E_SWITCH_RELEASED, IDLE]

  - [SLEEP,   LINK_UP,       -, IDLE]
  - [SLEEP,   ESTOP,         -, ERROR]
