# A request to the launcher to switch the robot's operating mode, published on `launch_state`
# (by ps3_2_cmd: L1 mapping, R1 mowing). The launcher stops the previous mode's nodes first.
Header header
uint8 IDLE=0             # neither mapping nor mowing nodes running
uint8 MAPPING=1          # mapping.launch: SLAM and field recording
uint8 MOWING=2           # mowing.launch: map_server, localization, planning, blade control
uint8 mode
