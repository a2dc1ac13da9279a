# ps3_2_cmd: the thesis's PS3 button map (figure 4.13). Other pads: change the indices.
buttons:
  reset: 0          # select
  start: 3          # start: toggles driving
  save_maps: 8      # L2
  mow: 9            # R2: toggles the mow motor
  mapping_mode: 10  # L1
  mowing_mode: 11   # R1
  estop: 12         # triangle
  save_pose: 14     # cross (X)
axes:
  linear: 1         # left stick up/down
  angular: 0        # left stick left/right
scale_linear: 0.3   # [m/s] at full stick
scale_angular: 1.0  # [rad/s] at full stick
