# A request to change the controller's switches and relays, published by state_mux on
# `change_state` after arbitration and turned into a `mower_state` call by the interface node.
#
# `mask` says which of the four request fields this message sets; fields whose bit is clear are
# left as they are. This lets a source that may only request some states (state_mux config,
# thesis listing A.3) change just those.
Header header
string source     # name of the state_mux input that won arbitration, e.g. "ps3"

uint8 RESET=1     # mask bit: `reset` is set by this request
uint8 START=2     # mask bit: `start` is set by this request
uint8 MOW=4       # mask bit: `mow` is set by this request
uint8 ESTOP=8     # mask bit: `estop` is set by this request
uint8 mask

bool reset        # true: reset event (leaves ERROR only if the e-switch is released)
bool start        # true: drive (IDLE -> RUN); false: stop driving (RUN/MOW -> IDLE)
bool mow          # true: blade on (RUN -> MOW); false: blade off (MOW -> RUN)
bool estop        # true: software e-stop (any state -> ERROR)
