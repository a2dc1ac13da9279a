# Rosshaun's dimensions: the one place for them. rosshaun_description builds the URDF from this
# file; the simulator, the interface node (odometry), the planners (cutter width) and the
# costmaps (footprint) read it too. Lengths in metres, angles in radians (REP 103).
# Positions are of the part's centre in base_link (centre of the drive axle, on the axle's
# height), x forward, y left, z up.

drive:
  wheel_radius: 0.0975          # drive wheel radius [m]
  wheel_width: 0.05             # drive wheel tyre width [m]
  wheel_separation: 0.42        # distance between the two drive wheels' contact points [m]
  motor_steps_per_rev: 200      # S: full steps per motor revolution (1.8 deg stepper)
  microsteps: 16                # M: microstepping set on the stepper drivers
  gear_ratio: 1.0               # delta: motor revolutions per wheel revolution
  max_wheel_speed: 4.0          # highest wheel angular velocity the steppers hold [rad/s]

chassis:
  length: 0.62                  # [m]
  width: 0.46                   # [m]
  height: 0.22                  # [m]
  x: 0.10                       # chassis box centre ahead of the axle [m]
  ground_clearance: 0.05        # underside of the chassis above the ground [m]

caster:
  radius: 0.04                  # caster wheel radius [m]
  x: -0.18                      # behind the axle [m]

turret:                         # the 3sd scanner; its scan plane is laser_link's x-y plane
  x: 0.30                       # [m]
  y: 0.0
  height_above_ground: 0.38     # scan plane above the ground [m]
  radius: 0.06                  # housing radius, for the model [m]
  sweep_min: -1.9199            # first ray of a sweep (-110 deg) [rad]
  sweep_max: 1.9199             # last ray of a sweep (+110 deg) [rad]
  step_angle: 0.0081812         # turret step: 7.5 deg / 16 microsteps = 0.46875 deg [rad]
  ultrasonic_offset: 0.38397    # left / right ultrasonic axis from the IR axis (22 deg) [rad]

imu:
  x: 0.0
  y: 0.0
  z: 0.12                       # on the electronics plate above the axle [m]

bumper:
  x: 0.43                       # front face of the bumper bar [m]
  width: 0.40                   # bar length across the robot [m]
  height_above_ground: 0.08     # lowest obstacle the bumper feels [m]

srf02:                          # ultrasonic front bar, named as the srf02/<name> topics
  height_above_ground: 0.15     # [m]
  field_of_view: 0.5236         # cone opening (about 30 deg) [rad]
  min_range: 0.16               # [m]
  max_range: 6.0                # [m]
  sensors:
    left_front:         {x: 0.41, y: 0.20, yaw: 0.6109}
    left_middle_front:  {x: 0.43, y: 0.07, yaw: 0.1745}
    right_middle_front: {x: 0.43, y: -0.07, yaw: -0.1745}
    right_front:        {x: 0.41, y: -0.20, yaw: -0.6109}

cutter:
  diameter: 0.30                # blade disc diameter, the cut width [m]
  x: 0.12                       # disc centre ahead of the axle [m]
  y: 0.0
  height_above_ground: 0.04     # cutting height [m]
