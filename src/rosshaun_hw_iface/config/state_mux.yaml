# state_mux sources (thesis listing A.3): which states each may request, how long it keeps control
# after its last message [s], and its priority (higher wins).
topics:
  - name: ps3
    states: {reset: true, start: true, mow: true, estop: true}
    timeout: 0.5
    priority: 50
  - name: cutter_controller
    states: {reset: false, start: false, mow: true, estop: false}
    timeout: 1.5
    priority: 10
