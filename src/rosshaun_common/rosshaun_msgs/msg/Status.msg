# Controller status, published by the Mega on `ardu_status` at about 10 Hz: the state machine's
# state, every switch, contact and relay, and counters for link health. Fixed-size fields only,
# so the firmware fills it without allocation.
Header header
uint8 state              # one of ControllerState's constants (INIT .. SLEEP)
uint8 last_event         # the event that caused the last transition (firmware event code)

bool bumper_left         # left bumper contact closed (the bumper has two redundant contacts)
bool bumper_right        # right bumper contact closed
bool e_switch            # hardware emergency switch pressed (HIGH)
bool button_start        # start button on the robot pressed
bool button_reset        # reset button on the robot pressed
bool relay_drive         # stepper driver supply relay closed
bool relay_cutter        # blade motor relay closed

uint16 loop_time_us      # duration of the firmware's last main loop [us]
uint32 sync_age_ms       # time since the last time sync from the host [ms]
