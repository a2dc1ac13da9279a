# Velocity mux inputs, the thesis's listing 4.6 (yocs_cmd_vel_mux format). Higher priority wins;
# an input counts as gone after `timeout` seconds without a message.
subscribers:
  - name:       "Navigation stack"
    topic:      "nav_vel"
    timeout:    0.5
    priority:   1
    short_desc: "move_base's velocity commands while mowing"
  - name:       "Keyboard operation"
    topic:      "key_vel"
    timeout:    0.5
    priority:   7
    short_desc: "key_teleop in a terminal"
  - name:       "Onboard joystick"
    topic:      "joy_vel"
    timeout:    0.5
    priority:   10
    short_desc: "PS3 pad through ps3_2_cmd"
publisher:      "cmd_vel"
